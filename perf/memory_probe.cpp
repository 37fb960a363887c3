// The machine's memory hierarchy as a kernel sees it (docs/performance.md, "Why 100k costs more
// per particle"): for working sets of 64 KB to --max-mb, the latency of a dependent load (a
// pointer chase over one pointer per 64-byte line in a random cyclic order: where the latency
// jumps, a cache level ends) and the rate of a streaming read (8 independent sums). A VM often
// reports no cache sizes; this measures what they are in effect.
//
//   rubble-memory-probe [--max-mb 256]
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <random>
#include <vector>

namespace
{
double seconds()
{
    return std::chrono::duration<double>( std::chrono::steady_clock::now().time_since_epoch() ).count();
}

// ns per dependent load over a working set of `bytes`.
double chaseLatency( std::size_t bytes )
{
    constexpr std::size_t kLine = 64 / sizeof( std::uintptr_t ); // one pointer per cache line
    const std::size_t n = bytes / 64;
    std::vector<std::uintptr_t> a( n * kLine );
    std::vector<std::size_t> order( n );
    std::iota( order.begin(), order.end(), std::size_t( 0 ) );
    std::shuffle( order.begin(), order.end(), std::mt19937_64( 1 ) );
    for ( std::size_t k = 0; k < n; ++k )
        a[order[k] * kLine] = reinterpret_cast<std::uintptr_t>( &a[order[( k + 1 ) % n] * kLine] );
    auto* p = reinterpret_cast<std::uintptr_t*>( a[order[0] * kLine] );
    for ( std::size_t k = 0; k < n; ++k ) // once round the cycle: the set in cache where it fits
        p = reinterpret_cast<std::uintptr_t*>( *p );
    const std::size_t steps = 20'000'000;
    const double t0 = seconds();
    for ( std::size_t k = 0; k < steps; ++k )
        p = reinterpret_cast<std::uintptr_t*>( *p );
    const double t1 = seconds();
    if ( p == nullptr ) // (keeps the chase)
        std::abort();
    return ( t1 - t0 ) / double( steps ) * 1e9;
}

// GB/s of a streaming read of `bytes`, repeated to ~4 GB read.
double streamRate( std::size_t bytes )
{
    const std::size_t n = bytes / sizeof( double );
    std::vector<double> a( n, 1.0 );
    const int reps = int( 4e9 / double( bytes ) ) + 1;
    double s[8] = {};
    const double t0 = seconds();
    for ( int r = 0; r < reps; ++r )
        for ( std::size_t i = 0; i + 8 <= n; i += 8 )
            for ( int l = 0; l < 8; ++l )
                s[l] += a[i + l];
    const double t1 = seconds();
    if ( std::accumulate( s, s + 8, 0.0 ) < 0.0 ) // (keeps the sums)
        std::abort();
    return double( reps ) * double( bytes ) / ( t1 - t0 ) / 1e9;
}
} // namespace

int main( int argc, char** argv )
{
    long max_mb = 256;
    for ( int k = 1; k < argc; ++k )
    {
        if ( std::strcmp( argv[k], "--max-mb" ) == 0 && k + 1 < argc )
            max_mb = std::atol( argv[++k] );
        else
        {
            std::fprintf( stderr, "rubble-memory-probe: unknown argument '%s' (accepted: --max-mb MB, default 256)\n",
                          argv[k] );
            return 2;
        }
    }
    if ( max_mb < 1 )
    {
        std::fprintf( stderr, "rubble-memory-probe: --max-mb %ld: must be at least 1\n", max_mb );
        return 2;
    }
    std::printf( "%10s %14s %14s\n", "working set", "load latency", "stream read" );
    for ( std::size_t kb = 64; kb <= std::size_t( max_mb ) * 1024; kb *= 2 )
        std::printf( "%7zu KB %11.1f ns %9.1f GB/s\n", kb, chaseLatency( kb * 1024 ), streamRate( kb * 1024 ) );
    return 0;
}
