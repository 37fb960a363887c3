#pragma once
// Every spin.* key, read in one place (issue 16, "one reader per parameter"): the spin path, the
// controller's disruption and shedding rules, the T_c3 branch window and the stop rule. The run
// floor (SpinPath, SpinController, SpinBranches, the run driver, ForceField, SpinLimits) and the
// floors above read spin parameters through it. Keys, units and ranges: docs/config.md.
#include "core/Config.hpp"

#include <string>

namespace rubble
{
struct SpinParams
{
    // (The keys, with their defaults: SpinKeys.cpp; fromConfig reads every one.)
    bool enabled = false;
    // The path: a table of (t_s, T_h) when table_file is set, else the three phases of SPEC.
    std::string table_file;
    double period_start_h = 0, period_inter_h = 0, period_final_h = 0; // h
    double time_start_s = 0, time_inter_s = 0, time_final_s = 0;       // s
    int rests = 0;
    double rest_s = 0;
    double hold_from_s = -1; // from this time on the period is held (a T_c3 hold run); < 0: never
    // Disruption and shedding (SpinController).
    double disruption_axis_drop = 0, disruption_packing_drop = 0, shed_distance_factor = 0;
    // Branch checkpoints for the T_c3 search (SpinBranches); branch_period_max_h <= 0: none.
    double branch_period_min_h = 0, branch_period_max_h = 0, branch_step_h = 0;
    double stop_after_disruption_s = 0; // end the run this long after a global disruption; 0: never

    static SpinParams fromConfig( const Config& c );
};
} // namespace rubble
