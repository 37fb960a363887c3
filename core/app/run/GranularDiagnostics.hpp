#pragma once
// One diagnostics pass over a granular body (SPEC "Diagnostics"): Voronoi packing of the internal
// particles bounded by the shape model (Eqs. 13-14), coordination (mean, fractions with 0 and 1
// contacts), particle and RVE stresses with their principal values, s, p and the mobilized
// friction angle (Eqs. 15-16, 20-21) and their extremes. Host-side: the state is copied to the
// host at each pass (an I/O boundary, like a snapshot).
#include "ForceField.hpp"
#include "SpinController.hpp"

#include "analysis/GranularStress.hpp"
#include "analysis/ShapeModel.hpp"
#include "analysis/Tessellation.hpp"

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace rubble
{
class Hdf5File;

struct GranularRow
{
    double eta_b = NAN;  // internal packing fraction
    double internal = 0; // internal particles
    double zero_contact_fraction = NAN, one_contact_fraction = NAN;
    double s_max = NAN, p_max = NAN, theta_max_deg = NAN, antisymmetry_max = NAN; // Pa, Pa, deg, -
    double rve_s_max = -1, rve_p_max = -1, rve_theta_max = -1, rves = 0;
    double voronoi_s = 0, pass_s = 0; // wall time of the tessellation and of the whole pass
};

struct GranularFields // per particle, for snapshots
{
    std::vector<double> volume, depth;
    StressField stress;
};

// Writes the per-particle and per-RVE fields of one pass into a snapshot (/analysis; docs/file-formats.md).
void writeGranularFields( Hdf5File& f, const GranularFields& g, const HostState& host );

class GranularDiagnostics
{
  public:
    // shape: the boundary of the tessellation in the body frame (null: the sphere holding the body).
    GranularDiagnostics( const Config& config, std::optional<TriangleMesh> shape, const HostState& initial );

    GranularRow compute( const HostState& h, const ForceField& forces, const SpinController* spin,
                         GranularFields* fields = nullptr ) const;
    bool hasShape() const { return _shape.has_value(); }

  private:
    std::optional<TriangleMesh> _shape;
    double _internal_depth = 0;
    std::size_t _rve_particles = 300;
    Tessellation _tessellation = Tessellation::plain;
};

// Too coarse to mean anything: eta_B averages the internal particles (deeper than the internal
// depth) and theta_max, s_max, p_max are extremes over RVEs of ~analysis.rve_particles particles.
// With fewer than kMinInternalParticles internal particles or kMinRves RVEs those are a handful of
// grains, not a packing or a stress field (a ~300-sphere PP1 has one internal particle). Returns a
// one-line warning naming both counts and the limits, or "" when the model is fine.
inline constexpr double kMinInternalParticles = 100, kMinRves = 4;
std::string resolutionWarning( double internal_particles, double rves );

// The same check for a pile at rest (the builder's report): Voronoi cells bounded by the shape,
// internal = deeper than 2 r_max (analysis.internal_depth_m's default), RVEs as the run makes them.
std::string pileResolutionWarning( const std::vector<Vec3>& x, const std::vector<double>& radius,
                                   const TriangleMesh& shape, std::size_t rve_particles );

// The shape stored in a pile file (initial.file), if there is one.
std::optional<TriangleMesh> pileShapeOf( const Config& config );
} // namespace rubble
