#pragma once
// Initial particle sets the run driver can start from.
#include "core/Config.hpp"
#include "core/Random.hpp"
#include "core/Snapshot.hpp"

namespace rubble
{
// A uniform random cloud of equal spheres inside a ball (initial.* keys), non-overlapping (centres
// at least one diameter apart, by rejection), at rest or in rigid rotation about +z.
HostState makeCloud( const Config& config, Random& rng );

// The particles of the configured initial condition (cloud or HDF5 snapshot).
HostState makeInitialState( const Config& config, Random& rng );
} // namespace rubble
