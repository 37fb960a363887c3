// Gravity benchmarks: direct summation (pair interactions/s). The octree joins with its issue.
#include "BenchSupport.hpp"

#include "tree/DirectGravity.hpp"

#include <chrono>

namespace rubble::bench
{
namespace
{
void directSum( benchmark::State& state )
{
    const auto n = static_cast<Index>( state.range( 0 ) );
    auto s = copyState<Mem>( randomCloud( n, 1000.0, 4 ) );
    Kokkos::View<double* [3], Mem> acc( "acc", n );
    Kokkos::View<double*, Mem> phi( "phi", n );
    Exec space;
    for ( auto _ : state )
    {
        space.fence();
        const auto t0 = std::chrono::steady_clock::now();
        directGravity( space, s, acc, phi );
        space.fence();
        state.SetIterationTime( std::chrono::duration<double>( std::chrono::steady_clock::now() - t0 ).count() );
    }
    setRate( state, double( n ) * double( n - 1 ), "interactions/s" );
}
} // namespace

void registerGravityBenchmarks()
{
    for ( auto n : sizes( { 1000, 4000, 16000 }, 256 ) )
        benchmark::RegisterBenchmark( "gravity_direct", directSum )
            ->Arg( n )
            ->UseManualTime()
            ->Unit( benchmark::kMillisecond );
}
} // namespace rubble::bench
