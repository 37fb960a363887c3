#pragma once
// Initial particle sets the run driver can start from.
#include "core/Config.hpp"
#include "core/Random.hpp"
#include "core/Snapshot.hpp"

#include <string>
#include <vector>

namespace rubble
{
// Centres for spheres of the given radii, uniformly at random inside a ball of radius ball_radius
// (each sphere wholly inside), none overlapping: rejection sampling on a hash grid of cell 2 r_max,
// largest spheres first. Throws InputError when the spheres fill more than max_fill of the ball.
std::vector<Vec3> placeInBall( const std::vector<double>& radii, double ball_radius, Random& rng,
                               double max_fill = 0.3 );

// A uniform random cloud of equal spheres inside a ball (initial.* keys), non-overlapping (centres
// at least one diameter apart, by rejection), at rest or in rigid rotation about +z.
HostState makeCloud( const Config& config, Random& rng );

// Refuses (InputError naming `what` and the figures) n particles that would need more memory than
// this machine has (~2.6 KB per particle with output; docs/performance.md).
void checkMemoryFor( Index n, const std::string& what );

// Scales every mass and moment of inertia of `particles` (read from pile_file) by
// bulk_density / the pile's recorded /pile bulk_density_kg_m3, so that the body keeps its shape
// and arrangement and has the given bulk density (Table 4: rho_B = 2100 M_a/M_P). Returns the
// factor; InputError (naming `source`) when the file records no positive density.
double scaleToBulkDensity( HostState& particles, const std::string& pile_file, double bulk_density,
                           const std::string& source );

// The particles of the configured initial condition (cloud or HDF5 snapshot; a pile's masses
// scaled to initial.bulk_density_kg_m3 when that is set).
HostState makeInitialState( const Config& config, Random& rng );
} // namespace rubble
