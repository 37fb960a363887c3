#include "RunSchedule.hpp"

#include "RunParams.hpp"

#include "core/Error.hpp"

#include <cstdio>

namespace rubble
{
OutputSchedule::OutputSchedule( const OutputParams& o, double time_s )
    : _snap_dt( o.snapshot_interval_s ), _ckpt_dt( o.checkpoint_interval_s ),
      _ckpt_wall( o.checkpoint_wall_interval_s ), _diag_dt( o.diagnostics_interval_s ),
      _next_snap( next( _snap_dt, time_s ) ), _next_ckpt( next( _ckpt_dt, time_s ) ),
      _next_diag( next( _diag_dt, time_s ) )
{
}

bool OutputSchedule::checkpointDue( double time_s, double eps, double wall_s )
{
    const bool wall_due = _ckpt_wall > 0 && wall_s - _last_checkpoint_wall >= _ckpt_wall;
    if ( time_s >= _next_ckpt - eps || wall_due )
    {
        _next_ckpt = next( _ckpt_dt, time_s );
        return true;
    }
    return false;
}

void checkStepBudget( const Config& c, double remaining_s, double dt_s, const std::string& reason )
{
    const double budget = double( RunParams::fromConfig( c ).step_budget );
    const double steps = remaining_s > 0 ? remaining_s / dt_s : 0.0;
    if ( budget > 0 && steps > budget )
    {
        char msg[400];
        std::snprintf( msg, sizeof msg,
                       "%s: %.3g s to run.t_end_s at a time step of %.6g s (%s) is %.3g steps, more than "
                       "run.step_budget = %.3g: check run.dt_s, contact.k_n_N_m and the radii, or raise "
                       "run.step_budget (0 = no bound)",
                       c.sourceName().c_str(), remaining_s, dt_s, reason.c_str(), steps, budget );
        throw InputError( msg );
    }
}

void checkFreshTimeStep( const Config& c, double dt_s, const std::string& reason )
{
    // A run that cannot make progress is an error, not a run of 0 steps (issue 15 item 8).
    const double t_end = RunParams::fromConfig( c ).t_end_s;
    if ( !std::isfinite( dt_s ) || !( dt_s > 0 ) || dt_s > t_end )
    {
        char msg[240];
        std::snprintf( msg, sizeof msg,
                       "%s: the time step %.6g s (%s) is not a positive number below run.t_end_s = %.6g s: "
                       "the run could not make progress",
                       c.sourceName().c_str(), dt_s, reason.c_str(), t_end );
        throw InputError( msg );
    }
    checkStepBudget( c, t_end, dt_s, reason );
}
} // namespace rubble
