#pragma once
// The [build] section as the builder reads it, filled by one fromConfig beside its keys
// (BuildKeys.cpp); PileBuilder and the random packing take it instead of the whole Config.
#include "core/Config.hpp"

#include <cstdint>
#include <string>

namespace rubble
{
struct BuildParams
{
    std::string source; // the configuration's file name, for messages
    std::string name, shape_file, shape_facets_file, shape_units, packing, core, work_dir, output;
    double radius_min_m = 0, radius_max_m = 0, size_exponent = 0;
    std::int64_t max_particles = 0, target_particles = 0;
    double core_radius_m = 0, core_density_ratio = 1, carve_depth_radii = 0, hcp_gap_fraction = 0;
    double bulk_density_kg_m3 = 0, pile_margin_m = 0;
    // the random packing's collapse, shake and settle
    double cloud_fill = 0, eps = 0, steps_per_collision = 0, collapse_time_s = 0;
    double shake_gravity_m_s2 = 0, shake_gamma = 0, shake_frequency_hz = 0, shake_cycles = 0, shake_ramp_s = 0;
    double settle_time_s = 0;
    static BuildParams fromConfig( const Config& c );
};
} // namespace rubble
