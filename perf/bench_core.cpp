// Core benchmarks: the leapfrog step (particle-steps/s), permute (particles/s, bytes/particle)
// and snapshot writing (bytes/s).
#include "BenchSupport.hpp"

#include "core/Snapshot.hpp"
#include "kernels/Leapfrog.hpp"

#include <chrono>
#include <cstdio>
#include <numeric>
#include <unistd.h>

namespace rubble::bench
{
namespace
{
using Clock = std::chrono::steady_clock;

void leapfrogStep( benchmark::State& state )
{
    const auto n = static_cast<Index>( state.range( 0 ) );
    auto s = copyState<Mem>( randomCloud( n, 1000.0, 1 ) );
    Exec space;
    for ( auto _ : state )
    {
        space.fence();
        const auto t0 = Clock::now();
        kick( space, s, 0.5 );
        drift( space, s, 1.0 );
        kick( space, s, 0.5 );
        space.fence();
        state.SetIterationTime( std::chrono::duration<double>( Clock::now() - t0 ).count() );
    }
    setRate( state, double( n ), "particle-steps/s" );
    state.counters["bytes_per_particle"] = double( bytesPerParticle() );
}

void permuteState( benchmark::State& state )
{
    const auto n = static_cast<Index>( state.range( 0 ) );
    auto s = copyState<Mem>( randomCloud( n, 1000.0, 2 ) );
    Kokkos::View<Index*, Mem> perm( "perm", n );
    Kokkos::parallel_for(
        Kokkos::RangePolicy<Exec>( 0, n ), KOKKOS_LAMBDA( const Index i ) { perm( i ) = ( i * 7919 ) % n; } );
    Exec space;
    for ( auto _ : state )
    {
        space.fence();
        const auto t0 = Clock::now();
        s.permute( space, perm );
        space.fence();
        state.SetIterationTime( std::chrono::duration<double>( Clock::now() - t0 ).count() );
    }
    setRate( state, double( n ), "particles/s" );
    state.counters["bytes_per_particle"] = double( bytesPerParticle() );
}

void snapshotWrite( benchmark::State& state )
{
    const auto n = static_cast<Index>( state.range( 0 ) );
    const HostState h = randomCloud( n, 1000.0, 3 );
    const std::string path = "/tmp/rubble-bench-" + std::to_string( getpid() ) + ".h5";
    for ( auto _ : state )
    {
        const auto t0 = Clock::now();
        writeSnapshot( path, h, { 0.0, 0, 1.0, "" } );
        state.SetIterationTime( std::chrono::duration<double>( Clock::now() - t0 ).count() );
    }
    std::remove( path.c_str() );
    std::remove( ( path.substr( 0, path.size() - 3 ) + ".xmf" ).c_str() );
    setRate( state, double( n * bytesPerParticle() ), "bytes/s" );
}
} // namespace

void registerCoreBenchmarks()
{
    for ( auto n : sizes( { 10000, 100000, 1000000 }, 1000 ) )
        benchmark::RegisterBenchmark( "leapfrog_step", leapfrogStep )
            ->Arg( n )
            ->UseManualTime()
            ->Unit( benchmark::kMillisecond );
    for ( auto n : sizes( { 100000, 1000000 }, 1000 ) )
        benchmark::RegisterBenchmark( "permute", permuteState )
            ->Arg( n )
            ->UseManualTime()
            ->Unit( benchmark::kMillisecond );
    for ( auto n : sizes( { 100000 }, 1000 ) )
        benchmark::RegisterBenchmark( "snapshot_write", snapshotWrite )
            ->Arg( n )
            ->UseManualTime()
            ->Unit( benchmark::kMillisecond );
}
} // namespace rubble::bench
