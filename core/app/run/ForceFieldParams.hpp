#pragma once
// The [gravity], [contact] and [walls] sections as the force field reads them, filled by one
// fromConfig (ForceFieldParams.cpp; the keys: ForceFieldKeys.cpp).
#include "contact/ContactMaterial.hpp"
#include "core/Config.hpp"
#include "core/Types.hpp"

#include <string>

namespace rubble
{
struct GravityParams
{
    std::string method; // "tree", "direct", "none"
    int refresh_steps = 1;
    double refresh_s = 0; // > 0: refresh_steps from the time step (ForceField::setTimeStep)
    double theta = 0.5;
    int leaf_size = 16, group_size = 64;
    Vec3 external_m_s2;
    double external_ramp_s = 0;
};

struct ContactSettings
{
    bool enabled = true;
    ContactMaterial material; // k_n 0: chosen by the stiffness advisor
    double skin_m = 0;
    long rebuild_every_steps = 0;     // also rebuild the list every this many steps (0: by displacement only)
    bool lanes = true;                // pair contacts in vector lanes where the build has them
    std::string force_sum = "gather"; // "gather" (thread-count independent bits) or "scatter"
    std::string stiffness_load;       // "static", "impact"
    double load_factor = 1, overlap_target_fraction = 0.01, steps_per_collision = 40;
    double calibrate_stiffness_at_s = 0; // 0: never
    double overlap_warn_fraction = 0, overlap_stop_fraction = 0;
    double rank_rebalance_imbalance = 1.05;        // several ranks: repartition above this max/mean cost
    std::string rank_decomposition = "replicated"; // several ranks: "replicated" or "domain" (RankDomain)
};

struct WallsParams
{
    std::string kind; // "none", "floor", "shell", "planes"
    double floor_z_m = 0, shell_radius_m = 0, shake_amplitude_m = 0, shake_frequency_hz = 0;
    FloatRows planes; // [x, y, z, n_x, n_y, n_z] per plane
};

struct ForceFieldParams
{
    GravityParams gravity;
    ContactSettings contact;
    WallsParams walls;
    static ForceFieldParams fromConfig( const Config& c );
};
} // namespace rubble
