#pragma once
// The rigid-body state of a set of particles from its sums (kernels/RigidBody.hpp): centre of
// mass and its velocity, angular momentum and inertia tensor about the centre of mass, the body's
// angular velocity w = I^-1 L and its principal axes.
#include "core/Types.hpp"

#include <array>

namespace rubble
{
struct BodyFrame
{
    double mass = 0;
    Vec3 centre, velocity, angular_momentum, omega;
    std::array<std::array<double, 3>, 3> inertia{}; // about the centre, kg m^2
    std::array<double, 3> moments{};                // ascending
    std::array<Vec3, 3> axes{};                     // unit principal axes (axes[2]: largest moment)
};

// sums: m, mx[3], p[3], l[3], s[6] (xx yy zz xy xz yz), sum I_i (see BodySums).
BodyFrame bodyFrame( const double* sums );

// Rotation matrix (row-major) by angle |a| about a / |a| (Rodrigues); identity for a = 0.
std::array<double, 9> rotationMatrix( const Vec3& a );
// c = a b for row-major 3x3 matrices.
std::array<double, 9> matmul( const std::array<double, 9>& a, const std::array<double, 9>& b );
} // namespace rubble
