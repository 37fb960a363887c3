#pragma once
// Hexagonal close packing (ABAB stacking of triangular layers; packing fraction pi/(3 sqrt 2) =
// 0.7405 when the spheres touch), built directly: the paper's HCP model and the RCPC core.
#include "SpherePacking.hpp"

namespace rubble
{
// Spheres of radius r on an HCP lattice with nearest-neighbour distance 2 r (1 + gap), a lattice
// site at the origin, keeping the centres with |x| <= ball_radius.
SpherePacking hcpBall( double r, double gap, double ball_radius, int group = 0 );
} // namespace rubble
