// The keys of the spin-up path and its controller (read by SpinParams::fromConfig).
#include "RunConfigSections.hpp"

#include "core/ConfigKeys.hpp"

namespace rubble
{
using namespace config_keys;

// [spin]: the spin-up path and its controller (docs/spinup.md).
std::vector<ConfigKey> spinConfigKeys()
{
    return {
        boolKey( "spin.enabled", false,
                 "Hold the main body's spin on the path below (a spin-up run) with the spin controller." ),
        floatKey( "spin.period_start_h", 5.0, "h", "T_start: period while settling (Table 5, path 1).", 0.0, inf,
                  true ),
        floatKey( "spin.period_inter_h", 3.0, "h", "T_inter: period at the end of the fast spin-up.", 0.0, inf, true ),
        floatKey( "spin.period_final_h", 2.26, "h", "T_final: period at the end of the slow spin-up, then held.", 0.0,
                  inf, true ),
        floatKey( "spin.time_start_s", 700.0, "s", "t_start: settling time at T_start.", 0.0, inf ),
        floatKey( "spin.time_inter_s", 7000.0, "s", "t_inter: duration of the fast spin-up to T_inter.", 0.0, inf ),
        floatKey( "spin.time_final_s", 320000.0, "s",
                  "t_final: duration of the slow spin-up to T_final, rests included.", 0.0, inf, true ),
        intKey( "spin.rests", 5, "Number of rests (settle-down times) between the slow spin-up stages.", 0, 1e6 ),
        floatKey( "spin.rest_s", 7000.0, "s", "Duration of each rest.", 0.0, inf ),
        stringKey( "spin.table_file", "",
                   "A CSV of 't_s, T_h' rows to use instead of the three-phase path (linear in T between rows)." ),
        floatKey( "spin.shed_distance_factor", 1.5, "",
                  "A particle farther from the main body's centre of mass than this times the body's initial radius "
                  "has been shed: it is left alone from then on.",
                  1.0, inf, true ),
        floatKey( "spin.disruption_axis_drop", 0.1, "",
                  "Global disruption: the main body's b/a or c/a (of its inertia ellipsoid, shed particles "
                  "excluded) falls this far below its value at the first diagnostics row.",
                  0.0, 1.0, true ),
        floatKey( "spin.disruption_packing_drop", 0.02, "",
                  "Global disruption: eta_B falls this far below its value at the first diagnostics row.", 0.0, 1.0,
                  true ),
        floatKey( "spin.hold_from_s", -1.0, "s",
                  "From this time on the period stays at its value then: a hold run branched from a spin-up's "
                  "branch checkpoint (-1 = follow the path).",
                  -1.0, inf ),
        floatKey( "spin.branch_period_max_h", 0.0, "h",
                  "Write a branch checkpoint (branch_T<T>h.h5, listed in branches.csv) each time the prescribed "
                  "period crosses a multiple of spin.branch_step_h between spin.branch_period_min_h and this (0 = "
                  "none): hold runs for the T_c3 search start from them.",
                  0.0, inf ),
        floatKey( "spin.branch_period_min_h", 0.0, "h", "Shortest period of the branch window.", 0.0, inf ),
        floatKey( "spin.branch_step_h", 0.01, "h", "Grid of the branch checkpoints (SPEC: 0.01 h).", 0.0, inf, true ),
        floatKey( "spin.stop_after_disruption_s", 0.0, "s",
                  "End the run this long after global disruption was detected (0 = run to run.t_end_s).", 0.0, inf ) };
}

} // namespace rubble
