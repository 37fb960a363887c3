#pragma once
// The parts of the time-step loop that are not physics: when it writes what (output intervals on
// a grid of simulated time, so that a restart keeps the schedule, plus a wall-clock checkpoint
// interval) and the step budget that refuses a run that would grind for ever. (The stop signals it
// listens to: core/StopSignals, shared with the study's job loop.)
#include "RunParams.hpp"

#include "core/Config.hpp"

#include <cmath>
#include <string>

namespace rubble
{
class OutputSchedule
{
  public:
    OutputSchedule( const OutputParams& o, double time_s );

    // What is due at time_s (eps: the loop's tolerance); due marks move to the next grid point.
    bool diagnosticsDue( double time_s, double eps ) { return due( time_s, eps, _diag_dt, _next_diag ); }
    bool snapshotDue( double time_s, double eps ) { return due( time_s, eps, _snap_dt, _next_snap ); }
    // A checkpoint on the grid of output.checkpoint_interval_s, or output.checkpoint_wall_interval_s
    // of wall time after the last one; checkpointWritten(wall) after writing it.
    bool checkpointDue( double time_s, double eps, double wall_s );
    void checkpointWritten( double wall_s ) { _last_checkpoint_wall = wall_s; }

  private:
    static double next( double interval, double time_s )
    {
        return interval > 0 ? ( std::floor( time_s / interval + 1e-9 ) + 1 ) * interval : INFINITY;
    }
    static bool due( double time_s, double eps, double interval, double& mark )
    {
        if ( time_s < mark - eps )
            return false;
        mark = next( interval, time_s );
        return true;
    }

    double _snap_dt, _ckpt_dt, _ckpt_wall, _diag_dt;
    double _next_snap, _next_ckpt, _next_diag;
    double _last_checkpoint_wall = 0.0;
};

// A time step or stiffness off by orders of magnitude (run.dt_s = 1e-300, contact.k_n_N_m =
// 1e300) would grind for ever: refuses, with the figure, a run that needs more steps to reach
// t_end than run.step_budget (issue 15 item 17). reason: where the time step came from.
void checkStepBudget( const Config& c, double remaining_s, double dt_s, const std::string& reason );
// A fresh run's time step: a positive number below run.t_end_s (else the run could not make
// progress: InputError), and within the step budget from t = 0.
void checkFreshTimeStep( const Config& c, double dt_s, const std::string& reason );
} // namespace rubble
