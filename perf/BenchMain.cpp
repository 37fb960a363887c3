// rubble-bench: Google Benchmark with Kokkos. Extra flag: --tiny (smallest sizes, for ctest).
// Results: --benchmark_out=FILE.json --benchmark_out_format=json (scripts/perf-run does this).
#include "BenchSupport.hpp"

#include "core/Random.hpp"

#include <cstring>

namespace rubble::bench
{
namespace
{
bool g_tiny = false;
}
bool tiny() { return g_tiny; }

std::vector<std::int64_t> sizes( std::vector<std::int64_t> full, std::int64_t tiny_size )
{
    return g_tiny ? std::vector<std::int64_t>{ tiny_size } : full;
}

HostState randomCloud( Index n, double big_r, std::uint64_t seed )
{
    Random rng( seed );
    HostState h( n );
    for ( Index i = 0; i < n; )
    {
        const double x = rng.uniform( -1, 1 ), y = rng.uniform( -1, 1 ), z = rng.uniform( -1, 1 );
        if ( x * x + y * y + z * z > 1 )
            continue;
        h.x( i, 0 ) = big_r * x;
        h.x( i, 1 ) = big_r * y;
        h.x( i, 2 ) = big_r * z;
        h.radius( i ) = 1.0;
        h.mass( i ) = 1e8;
        h.inertia( i ) = 0.4e8;
        h.id( i ) = i;
        ++i;
    }
    return h;
}

void setRate( benchmark::State& state, double items_per_iteration, const char* what )
{
    state.counters["rate"] = benchmark::Counter( items_per_iteration, benchmark::Counter::kIsIterationInvariantRate );
    state.SetLabel( what );
}

std::size_t bytesPerParticle()
{
    std::size_t bytes = 0;
    const HostState empty;
    HostState::visitFields(
        [&]( const char*, auto& view )
        {
            using V = std::decay_t<decltype( view )>;
            bytes += sizeof( typename V::value_type ) * ( V::rank == 2 ? 3 : 1 );
        },
        empty );
    return bytes;
}

void registerCoreBenchmarks();
void registerGravityBenchmarks();
void registerContactBenchmarks();
void registerAnalysisBenchmarks();
} // namespace rubble::bench

int main( int argc, char* argv[] )
{
    std::vector<char*> args;
    for ( int i = 0; i < argc; ++i )
        if ( std::strcmp( argv[i], "--tiny" ) == 0 )
            rubble::bench::g_tiny = true;
        else
            args.push_back( argv[i] );
    int n = static_cast<int>( args.size() );
    Kokkos::ScopeGuard kokkos( n, args.data() );
    benchmark::Initialize( &n, args.data() );
    rubble::bench::registerCoreBenchmarks();
    rubble::bench::registerGravityBenchmarks();
    rubble::bench::registerContactBenchmarks();
    rubble::bench::registerAnalysisBenchmarks();
    benchmark::AddCustomContext( "kokkos_execution_space", Kokkos::DefaultExecutionSpace::name() );
    benchmark::AddCustomContext( "kokkos_concurrency", std::to_string( Kokkos::DefaultExecutionSpace::concurrency() ) );
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}
