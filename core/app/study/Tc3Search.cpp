#include "Tc3Search.hpp"

#include "core/app/run/SpinLimits.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace rubble
{
std::string markName( double mark_h )
{
    char buf[48];
    std::snprintf( buf, sizeof buf, "hold_T%.4fh", mark_h );
    return buf;
}

// branches.csv of a spin-up (RunDriver::writeBranchCheckpoints), sorted by mark (shortest first).
std::vector<Branch> readBranches( const std::string& dir )
{
    std::vector<Branch> out;
    std::ifstream in( ( fs::path( dir ) / "branches.csv" ).string() );
    std::string line;
    while ( std::getline( in, line ) )
    {
        if ( line.empty() || line[0] == '#' )
            continue;
        std::replace( line.begin(), line.end(), ',', ' ' );
        std::istringstream is( line );
        Branch b;
        unsigned long long step = 0;
        double period = 0;
        if ( is >> b.mark_h >> b.time_s >> step >> period >> b.file )
        {
            b.file = ( fs::path( dir ) / b.file ).string();
            out.push_back( b );
        }
    }
    std::sort( out.begin(), out.end(), []( const Branch& a, const Branch& b ) { return a.mark_h < b.mark_h; } );
    // A resumed spin-up may list a mark twice (the same checkpoint rewritten): keep one.
    out.erase( std::unique( out.begin(), out.end(),
                            []( const Branch& a, const Branch& b ) { return std::abs( a.mark_h - b.mark_h ) < 1e-9; } ),
               out.end() );
    return out;
}

std::string searchState( const std::vector<int>& verdict, const std::vector<Branch>& br, int width,
                         std::size_t decided )
{
    const int K = static_cast<int>( verdict.size() );
    const auto [lo, hi] = searchBracket( verdict );
    const int open = hi - lo - 1, w = std::max( width, 1 );
    int rounds = 0; // (w + 1)-section: each round leaves 1 / (w + 1) of the open marks
    for ( long left = open; left > 0; left /= ( w + 1 ) )
        ++rounds;
    auto period = [&]( int k )
    {
        char b[32];
        std::snprintf( b, sizeof b, "%.2f h", br[k].mark_h );
        return std::string( b );
    };
    std::string text = std::to_string( decided ) + " hold(s) decided";
    if ( lo >= 0 )
        text += "; creeping at " + period( lo );
    if ( hi < K )
        text += "; stable at " + period( hi );
    // (nextSearchRound gallops until both sides are known, then splits the bracket.)
    if ( lo < 0 && hi == K )
        return text + "; the first hold is at T_c2's mark, " + std::to_string( open ) + " mark(s) open";
    if ( lo < 0 || hi == K )
        return text + "; looking for a " +
               ( lo < 0 ? "creeping mark below the stable" : "stable mark above the creeping" ) + " one, " +
               std::to_string( open ) + " mark(s) open";
    if ( open == 0 )
        return text + "; confirming the creep at " + period( lo ) + " one mark shorter";
    return text + "; " + std::to_string( open ) + " mark(s) open: about " + std::to_string( rounds ) +
           " more round(s) of up to " + std::to_string( w ) + " hold(s)";
}

HoldResult holdVerdict( const std::string& diagnostics_file, double hold_from_s, bool eta_events, bool lift_off )
{
    CreepTestOptions options;
    options.eta_events = eta_events;
    const HoldCreep c = holdCreepTest( diagnostics_file, hold_from_s, options );
    HoldResult r;
    r.creeping = c.disrupted || c.verdict.creeping;
    r.disrupted = c.disrupted;
    r.reason = c.disrupted ? "disrupted during the hold" : c.verdict.reason;
    r.hold_s = c.duration_s;
    r.verdict = c.verdict;
    r.lift_off_s = c.lift_off_s;
    if ( lift_off && !r.creeping && std::isfinite( c.lift_off_s ) )
    {
        char buf[160];
        std::snprintf( buf, sizeof buf,
                       "a sphere lifted off the surface at %.0f s of the hold (the farthest sphere %g%% farther out "
                       "than at the branch; creep_lift_off)",
                       c.lift_off_s, 100 * kLiftOffFraction );
        r.creeping = true;
        r.reason = buf;
    }
    return r;
}

int holdVerdictCode( const HoldResult& r ) { return r.disrupted ? kDisrupted : r.creeping ? kCreeping : kStable; }

bool creepConfirmed( const std::vector<int>& verdict, int k )
{
    return verdict[k] == kDisrupted || k == 0 || verdict[k - 1] >= kCreeping;
}

SearchBracket searchBracket( const std::vector<int>& verdict )
{
    SearchBracket b;
    const int K = static_cast<int>( verdict.size() );
    b.hi = K;
    for ( int k = 0; k < K && b.hi == K; ++k )
        if ( verdict[k] == kStable )
            b.hi = k;
    for ( int k = 0; k < b.hi; ++k )
        if ( verdict[k] >= kCreeping )
            b.lo = k;
    return b;
}

std::vector<int> nextSearchRound( const std::vector<int>& verdict, int start, int width )
{
    const int K = static_cast<int>( verdict.size() );
    if ( K == 0 )
        return {};
    start = std::clamp( start, 0, K - 1 );
    const auto [lo, hi] = searchBracket( verdict );
    bool any = false;
    for ( int v : verdict )
        any = any || v >= 0;
    if ( !any )
        return { start };
    // A start not held yet inside an open bracket (verdicts given from elsewhere; a study's replayed
    // rounds always hold the start first): first.
    if ( verdict[start] < 0 && start > lo && start < hi && ( lo < 0 || hi == K ) )
        return { start };
    const int w = std::max( width, 1 );
    std::vector<int> out;
    auto take = [&]( int idx )
    {
        if ( idx >= 0 && idx < K && verdict[idx] < 0 && std::find( out.begin(), out.end(), idx ) == out.end() )
            out.push_back( idx );
    };
    // One side still open: gallop away from the start, doubling the distance each hold (start ± 1,
    // 2, 4, 8, ...; the window's end last), so that a boundary next to T_c2 costs a hold or two.
    if ( hi == K && lo >= 0 )
    {
        for ( int at = lo; int( out.size() ) < w && at < K - 1; )
        {
            at = std::min( K - 1, std::max( at + 1, start + 2 * ( at - start ) ) );
            take( at );
        }
        return out;
    }
    if ( lo < 0 && hi < K )
    {
        for ( int at = hi; int( out.size() ) < w && at > 0; )
        {
            at = std::max( 0, std::min( at - 1, start - 2 * ( start - at ) ) );
            take( at );
        }
        return out;
    }
    // Closed: a trend below the stable mark is confirmed one mark shorter (false alarms and passing
    // events, e.g. one boulder settling, are not monotone in the period).
    // (Below the shortest stable mark hi nothing is stable, so an unconfirmed lo has lo - 1 unheld.)
    if ( hi - lo == 1 )
        return creepConfirmed( verdict, lo ) ? std::vector<int>{} : std::vector<int>{ lo - 1 };
    // Both sides known: split the bracket between the longest creeping and the shortest stable mark.
    const int gap = hi - lo - 1;
    const int k = std::min( w, gap );
    for ( int j = 1; j <= k; ++j )
    {
        const int idx = lo + static_cast<int>( std::lround( double( hi - lo ) * j / ( k + 1 ) ) );
        if ( idx > lo && idx < hi )
            take( idx );
    }
    return out;
}

SearchReplay replaySearch( const std::vector<int>& known, int start, int width )
{
    SearchReplay r;
    r.verdict.assign( known.size(), -1 );
    // Each round takes at least one unheld mark, so this ends within known.size() rounds.
    for ( ;; )
    {
        const std::vector<int> round = nextSearchRound( r.verdict, start, width );
        for ( int idx : round )
            if ( known[idx] < 0 )
                r.pending.push_back( idx );
        if ( round.empty() || !r.pending.empty() )
            return r;
        for ( int idx : round )
            r.verdict[idx] = known[idx];
    }
}

} // namespace rubble
