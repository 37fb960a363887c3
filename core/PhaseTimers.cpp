#include "PhaseTimers.hpp"

#include <Kokkos_Core.hpp>

#include <cstdio>

namespace rubble
{
namespace
{
// In the order of enum Phase.
constexpr const char* kPhaseNames[] = { "contact lists", "contact forces",       "gravity",
                                        "rank exchange", "integration",          "spin control",
                                        "health checks", "diagnostics+analysis", "output" };
static_assert( sizeof( kPhaseNames ) / sizeof( kPhaseNames[0] ) == static_cast<int>( Phase::Count ),
               "a name for every phase" );
} // namespace

const char* phaseName( Phase p ) { return kPhaseNames[static_cast<int>( p )]; }

double PhaseTimers::total() const
{
    double s = 0;
    for ( double x : _seconds )
        s += x;
    return s;
}

std::string PhaseTimers::report( double loop_s ) const
{
    std::string out = "  phase                   time (s)   share\n";
    char line[96];
    auto row = [&]( const char* name, double s )
    {
        std::snprintf( line, sizeof line, "  %-22s %10.4g  %5.1f%%\n", name, s, loop_s > 0 ? 100.0 * s / loop_s : 0.0 );
        out += line;
    };
    for ( int p = 0; p < static_cast<int>( Phase::Count ); ++p )
        if ( p != static_cast<int>( Phase::RankExchange ) || _seconds[p] > 0 ) // (one rank: no row)
            row( phaseName( static_cast<Phase>( p ) ), _seconds[p] );
    row( "other", std::max( 0.0, loop_s - total() ) );
    return out;
}

ScopedPhase::ScopedPhase( PhaseTimers* timers, Phase p )
    : _timers( timers ), _phase( p ), _start( std::chrono::steady_clock::now() )
{
}

ScopedPhase::~ScopedPhase()
{
    if ( !_timers )
        return;
    Kokkos::fence();
    _timers->add( _phase, std::chrono::duration<double>( std::chrono::steady_clock::now() - _start ).count() );
}
} // namespace rubble
