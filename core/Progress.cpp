#include "Progress.hpp"

#include <cmath>
#include <cstdio>

namespace rubble
{
Progress::Progress( double t_start_s, double t_end_s, double interval_wall_s )
    : _t_start( t_start_s ), _t_end( t_end_s ), _interval( interval_wall_s ), _wall_start( Clock::now() ),
      _last_print( _wall_start )
{
}

double Progress::elapsedWall() const { return std::chrono::duration<double>( Clock::now() - _wall_start ).count(); }

std::string Progress::formatDuration( double seconds )
{
    if ( !std::isfinite( seconds ) || seconds < 0 )
        return "--";
    const long s = std::lround( seconds );
    char buf[32];
    if ( s >= 3600 )
        std::snprintf( buf, sizeof buf, "%ldh%02ldm%02lds", s / 3600, ( s / 60 ) % 60, s % 60 );
    else if ( s >= 60 )
        std::snprintf( buf, sizeof buf, "%ldm%02lds", s / 60, s % 60 );
    else
        std::snprintf( buf, sizeof buf, "%lds", s );
    return buf;
}

bool Progress::update( std::uint64_t step, double t_s, std::size_t n_particles, bool force )
{
    if ( !_started )
    {
        _first_step = step;
        _started = true;
    }
    const auto now = Clock::now();
    if ( !force && std::chrono::duration<double>( now - _last_print ).count() < _interval )
        return false;
    _last_print = now;
    _last_step = step;
    const double wall = elapsedWall();
    const double done = ( t_s - _t_start ) / ( _t_end - _t_start );
    const double rate = wall > 0 ? double( step - _first_step ) * double( n_particles ) / wall : 0.0;
    const double eta = done > 0 ? wall * ( 1.0 - done ) / done : NAN;
    std::fprintf( stderr, "step %10llu  t = %.6g s (%5.1f%%)  %.3g particle-steps/s  elapsed %s  ETA %s\n",
                  static_cast<unsigned long long>( step ), t_s, 100.0 * done, rate, formatDuration( wall ).c_str(),
                  formatDuration( eta ).c_str() );
    return true;
}
} // namespace rubble
