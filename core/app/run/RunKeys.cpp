// The keys of the time loop and its files (read by RunDriver, RunSchedule, RunHealth).
#include "RunConfigSections.hpp"
#include "RunParams.hpp"

#include "core/ConfigKeys.hpp"

namespace rubble
{
using namespace config_keys;

// [run]: the time loop.
std::vector<ConfigKey> runConfigKeys()
{
    return {
        floatKey( "run.t_end_s", 2000.0, "s", "Simulated time at which the run ends.", 0.0, inf, true ),
        floatKey( "run.dt_s", 0.0, "s",
                  "Time step. 0 chooses it: 1/50 of the shortest pair orbital time scale sqrt(r_min^3/(G m_max)); "
                  "the choice and its reason are printed at start. A restart keeps the checkpoint's time step unless "
                  "this is given.",
                  0.0, inf ),
        intKey( "run.max_steps", 0, "Stop after this many steps (0 = no limit; for tests and benchmarks).", 0, 9.2e18 ),
        intKey( "run.step_budget", 1000000000,
                "Refuse to start (or resume) a run that needs more steps than this to reach run.t_end_s "
                "(t_end / dt; 0 = no bound): a time step or stiffness off by orders of magnitude is an error, "
                "not a run that never ends. The paper's 100,000-particle spin-up needs ~1e6.",
                0, 9.2e18 ),
        intKey( "run.seed", 20170101, "Seed of the random number generator (initial conditions).", 0, 9.2e18 ) };
}

// [output]: files and progress.
std::vector<ConfigKey> outputConfigKeys()
{
    return { stringKey( "output.dir", "output", "Directory for snapshots, checkpoints and the diagnostics table." ),
             floatKey( "output.snapshot_interval_s", 600.0, "s",
                       "Simulated time between snapshots (0 = first and last only).", 0.0, inf ),
             floatKey( "output.checkpoint_interval_s", 1500.0, "s",
                       "Simulated time between checkpoints (0 = at the end only).", 0.0, inf ),
             floatKey( "output.checkpoint_wall_interval_s", 900.0, "s",
                       "Also checkpoint after this much wall-clock time (0 = never on wall time).", 0.0, inf ),
             floatKey( "output.diagnostics_interval_s", 30.0, "s",
                       "Simulated time between rows of the diagnostics table.", 0.0, inf, true ),
             floatKey( "output.progress_interval_wall_s", 5.0, "s", "Wall-clock time between progress lines on stderr.",
                       0.0, inf, true ) };
}

// [safety]: health checks.
std::vector<ConfigKey> safetyConfigKeys()
{
    return { floatKey( "safety.max_distance_m", 0.0, "m",
                       "A particle farther than this from the centre of mass stops the run with a checkpoint "
                       "(a numerical blow-up). 0 = 1000 times the initial radius of the system.",
                       0.0, inf ) };
}

RunParams RunParams::fromConfig( const Config& c )
{
    RunParams p;
    p.t_end_s = c.getFloat( "run.t_end_s" );
    p.dt_s = c.getFloat( "run.dt_s" );
    p.max_steps = static_cast<std::uint64_t>( c.getInt( "run.max_steps" ) );
    p.step_budget = static_cast<std::uint64_t>( c.getInt( "run.step_budget" ) );
    p.seed = static_cast<std::uint64_t>( c.getInt( "run.seed" ) );
    return p;
}

OutputParams OutputParams::fromConfig( const Config& c )
{
    OutputParams p;
    p.dir = c.getString( "output.dir" );
    p.snapshot_interval_s = c.getFloat( "output.snapshot_interval_s" );
    p.checkpoint_interval_s = c.getFloat( "output.checkpoint_interval_s" );
    p.checkpoint_wall_interval_s = c.getFloat( "output.checkpoint_wall_interval_s" );
    p.diagnostics_interval_s = c.getFloat( "output.diagnostics_interval_s" );
    p.progress_interval_wall_s = c.getFloat( "output.progress_interval_wall_s" );
    p.safety_max_distance_m = c.getFloat( "safety.max_distance_m" );
    return p;
}
} // namespace rubble
