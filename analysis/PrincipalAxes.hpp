#pragma once
// Shape of a particle system (SPEC "Diagnostics"): principal axes of the inertia tensor of all
// particles (shed ones included) about their centre of mass, and the extents a >= b >= c along them.
#include "core/Snapshot.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace rubble
{
struct PrincipalAxes
{
    std::array<double, 3> centre{};              // centre of mass, m
    std::array<double, 3> moments{};             // principal moments, ascending, kg m^2
    std::array<std::array<double, 3>, 3> axes{}; // unit vectors, axes[k] belongs to moments[k]
    std::array<double, 3> extent{};              // a >= b >= c: full extent (max - min, plus radii) along the axes, m
    double ratioBA() const { return extent[1] / extent[0]; }
    double ratioCA() const { return extent[2] / extent[0]; }
    // Axis ratios of the ellipsoid with these principal moments (a^2 ~ I_2 + I_3 - I_1, ...): set by
    // the whole mass, so one sphere far out changes them by its mass share, not by its distance.
    double ellipsoidRatioBA() const;
    double ellipsoidRatioCA() const;
};

// Host-side; the state must be on the host (an I/O boundary). With `include` (one flag per owned
// particle), only the flagged particles count: the main body without its shed particles.
PrincipalAxes computePrincipalAxes( const HostState& particles, const std::vector<std::uint8_t>* include = nullptr );
} // namespace rubble
