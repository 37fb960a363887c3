// The machine's memory hierarchy as a kernel sees it (docs/performance.md, "Why 100k costs more
// per particle"): for working sets of 64 KB to --max-mb, the latency of a dependent load (a
// pointer chase over one pointer per 64-byte line in a random cyclic order: where the latency
// jumps, a cache level ends) and the rate of a streaming read (8 independent sums). A VM often
// reports no cache sizes; this measures what they are in effect. With --cores, also what two
// threads on two cores pay to share data (docs/performance.md, "Two threads, two cache domains"):
// the round trip of a cache line between them, and the rate at which one reads lines the other
// has just written, against re-reading them itself: where the two cores share no cache, both
// are several times worse, and a kernel's threads had better keep to their own particles.
//
//   rubble-memory-probe [--max-mb 256] [--cores]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

#if defined( __linux__ )
#include <pthread.h>
#include <sched.h>
#endif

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
// Puts the calling thread on CPU `cpu` where the system allows it (else leaves it to the scheduler:
// two busy threads on two free cores land on both anyway).
void pinTo( int cpu )
{
#if defined( __linux__ )
    cpu_set_t set;
    CPU_ZERO( &set );
    CPU_SET( cpu, &set );
    pthread_setaffinity_np( pthread_self(), sizeof set, &set );
#else
    (void)cpu;
#endif
}

// ns for a cache line to go from one core to the other and back (two threads, one flag).
double roundTrip()
{
    alignas( 64 ) std::atomic<int> flag{ 0 };
    const int n = 200'000;
    std::thread other(
        [&]
        {
            pinTo( 1 );
            for ( int k = 0; k < n; ++k )
            {
                while ( flag.load( std::memory_order_acquire ) != 2 * k + 1 )
                {
                }
                flag.store( 2 * k + 2, std::memory_order_release );
            }
        } );
    const double t0 = seconds();
    for ( int k = 0; k < n; ++k )
    {
        flag.store( 2 * k + 1, std::memory_order_release );
        while ( flag.load( std::memory_order_acquire ) != 2 * k + 2 )
        {
        }
    }
    const double t1 = seconds();
    other.join();
    return ( t1 - t0 ) / n * 1e9;
}

// GB/s of reading `bytes` (one load per line, 8 independent sums) that the other core has just
// written, and of reading them once more (then from this core's own caches).
void readOthersLines( std::size_t bytes, double& from_other, double& again )
{
    std::vector<double> a( bytes / sizeof( double ), 0.0 );
    std::atomic<int> stage{ 0 };
    std::thread writer(
        [&]
        {
            pinTo( 1 );
            std::fill( a.begin(), a.end(), 1.0 );
            stage.store( 1, std::memory_order_release );
            while ( stage.load( std::memory_order_acquire ) != 2 ) // (stays on its core meanwhile)
            {
            }
        } );
    while ( stage.load( std::memory_order_acquire ) != 1 )
    {
    }
    const auto read = [&]
    {
        double s[8] = {};
        const double t0 = seconds();
        for ( std::size_t i = 0; i + 64 <= a.size(); i += 64 ) // 8 lines per round, one load each
            for ( int l = 0; l < 8; ++l )
                s[l] += a[i + 8 * l];
        const double t1 = seconds();
        if ( std::accumulate( s, s + 8, 0.0 ) < 0.0 )
            std::abort();
        return double( bytes ) / ( t1 - t0 ) / 1e9;
    };
    from_other = read();
    again = read();
    stage.store( 2, std::memory_order_release );
    writer.join();
}
} // namespace

int main( int argc, char** argv )
{
    long max_mb = 256;
    bool cores = false;
    for ( int k = 1; k < argc; ++k )
    {
        if ( std::strcmp( argv[k], "--max-mb" ) == 0 && k + 1 < argc )
            max_mb = std::atol( argv[++k] );
        else if ( std::strcmp( argv[k], "--cores" ) == 0 )
            cores = true;
        else
        {
            std::fprintf( stderr,
                          "rubble-memory-probe: unknown argument '%s' (accepted: --max-mb MB, default 256; "
                          "--cores)\n",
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
    if ( !cores )
        return 0;
    if ( std::thread::hardware_concurrency() < 2 )
    {
        std::printf( "--cores: one CPU only, nothing to measure\n" );
        return 0;
    }
    pinTo( 0 );
    std::printf( "\ntwo cores (CPUs 0 and 1): a cache line's round trip %.0f ns\n", roundTrip() );
    std::printf( "%10s %22s %22s\n", "written", "read by the other core", "read again by it" );
    for ( std::size_t kb = 256; kb <= std::min<std::size_t>( 16384, std::size_t( max_mb ) * 1024 ); kb *= 4 )
    {
        double other = 0, again = 0;
        readOthersLines( kb * 1024, other, again );
        std::printf( "%7zu KB %17.1f GB/s %17.1f GB/s\n", kb, other, again );
    }
    return 0;
}
