// Gravity benchmarks: direct summation (pair interactions/s). The octree joins with its issue.
#include "BenchSupport.hpp"

#include "tree/DirectGravity.hpp"
#include "tree/TreeGravity.hpp"

#include <algorithm>
#include <cmath>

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
double seconds( const std::chrono::steady_clock::time_point& t0 )
{
    return std::chrono::duration<double>( std::chrono::steady_clock::now() - t0 ).count();
}

// Octree: build (sort, hierarchy, upward pass) + walk per evaluation. Counters: interactions/s,
// particles/s; for n <= 50000 also the rms relative error against direct summation and the
// speed-up over it.
void treeGravity( benchmark::State& state )
{
    const auto n = static_cast<Index>( state.range( 0 ) );
    const double theta = double( state.range( 1 ) ) / 10.0;
    auto s = copyState<Mem>( randomCloud( n, 1000.0, 5 ) );
    Kokkos::View<double* [3], Mem> acc( "acc", n );
    Kokkos::View<double*, Mem> phi( "phi", n );
    TreeGravity<Exec> tree( TreeParams{ theta, 16, 64 } );
    Exec space;
    double t_sum = 0;
    for ( auto _ : state )
    {
        space.fence();
        const auto t0 = std::chrono::steady_clock::now();
        tree.compute( space, s, acc, phi );
        space.fence();
        const double t = seconds( t0 );
        t_sum += t;
        state.SetIterationTime( t );
    }
    setRate( state, tree.stats().interactions, "interactions/s" );
    state.counters["particles_per_s"] =
        benchmark::Counter( double( n ), benchmark::Counter::kIsIterationInvariantRate );
    state.counters["interactions_per_particle"] = tree.stats().interactions / double( n );
    state.counters["build_ms"] = 1e3 * tree.stats().build_seconds;
    state.counters["walk_ms"] = 1e3 * tree.stats().walk_seconds;
    state.counters["particles_per_leaf"] = double( n ) / double( tree.stats().leaves );
    state.counters["particles_per_group"] = double( n ) / double( tree.stats().groups );
    if ( n <= 50000 && !tiny() )
    {
        Kokkos::View<double* [3], Mem> acc_d( "acc_d", n );
        Kokkos::View<double*, Mem> phi_d( "phi_d", n );
        space.fence();
        const auto t0 = std::chrono::steady_clock::now();
        directGravity( space, s, acc_d, phi_d );
        space.fence();
        const double t_direct = seconds( t0 );
        auto a = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), acc );
        auto d = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), acc_d );
        double sum = 0;
        for ( Index i = 0; i < n; ++i )
        {
            const double e = norm( load3( a, i ) - load3( d, i ) ) / norm( load3( d, i ) );
            sum += e * e;
        }
        state.counters["rms_error"] = std::sqrt( sum / double( n ) );
        state.counters["speedup_vs_direct"] = t_direct / ( t_sum / double( state.iterations() ) );
    }
}
} // namespace

void registerGravityBenchmarks()
{
    for ( auto n : sizes( { 10000, 50000, 100000, 1000000 }, 500 ) )
        for ( int theta10 : { 5, 7 } )
            benchmark::RegisterBenchmark( "gravity_tree", treeGravity )
                ->Args( { n, theta10 } )
                ->ArgNames( { "n", "theta10" } )
                ->UseManualTime()
                ->Unit( benchmark::kMillisecond );
    for ( auto n : sizes( { 1000, 4000, 16000 }, 256 ) )
        benchmark::RegisterBenchmark( "gravity_direct", directSum )
            ->Arg( n )
            ->UseManualTime()
            ->Unit( benchmark::kMillisecond );
}
} // namespace rubble::bench
