// Diagnostics benchmarks (issue: spin-up diagnostics < 10% of a run): the Voronoi tessellation of
// a carved Didymos-like pile bounded by its shape (cells/s, on all host threads), the granular
// stress of its contact network (contacts/s: Eq. 15 per particle, the RVE tree, Eq. 16 and the
// principal stresses), and both together (the analysis pass, particles/s).
#include "BenchSupport.hpp"

#include "analysis/DidymosModel.hpp"
#include "analysis/GranularStress.hpp"
#include "analysis/MeshDistance.hpp"
#include "analysis/VoronoiCells.hpp"
#include "core/Random.hpp"
#include "core/app/pile/HcpLattice.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <tuple>

namespace rubble::bench
{
namespace
{
using Clock = std::chrono::steady_clock;

struct Pile
{
    TriangleMesh shape;
    std::vector<Vec3> x;
    std::vector<double> r;
    std::vector<PairForce> contacts;
};

// ~n spheres of an HCP lattice inside the embedded shape, jittered by 1% of r, with a unit
// compressive force on every lattice contact (12 per interior sphere).
const Pile& pile( Index n )
{
    static std::map<Index, Pile> cache;
    auto it = cache.find( n );
    if ( it != cache.end() )
        return it->second;
    Pile p;
    p.shape = makeDidymosLike();
    centreAndAlign( p.shape );
    const double v = computeMassProperties( p.shape ).volume;
    const double r = std::cbrt( 0.74 * v / ( double( n ) * 4.0 / 3.0 * 3.14159265358979 ) );
    const SpherePacking lattice = hcpBall( r, 0.0, circumscribedRadius( p.shape ) + r );
    const MeshDistance dist( p.shape );
    Random rng( 5 );
    for ( std::size_t i = 0; i < lattice.size(); ++i )
        if ( dist.contains( lattice.centre[i] ) )
        {
            p.x.push_back( lattice.centre[i] +
                           0.01 * r * Vec3( rng.uniform( -1, 1 ), rng.uniform( -1, 1 ), rng.uniform( -1, 1 ) ) );
            p.r.push_back( r );
        }
    // Lattice neighbours by a cell list of size 2.1 r.
    std::map<std::tuple<int, int, int>, std::vector<std::size_t>> cells;
    const double h = 2.1 * r;
    auto cell = [&]( const Vec3& x ) {
        return std::make_tuple( int( std::floor( x.x / h ) ), int( std::floor( x.y / h ) ),
                                int( std::floor( x.z / h ) ) );
    };
    for ( std::size_t i = 0; i < p.x.size(); ++i )
        cells[cell( p.x[i] )].push_back( i );
    for ( std::size_t i = 0; i < p.x.size(); ++i )
    {
        const auto [cx, cy, cz] = cell( p.x[i] );
        for ( int dx = -1; dx <= 1; ++dx )
            for ( int dy = -1; dy <= 1; ++dy )
                for ( int dz = -1; dz <= 1; ++dz )
                {
                    auto c = cells.find( { cx + dx, cy + dy, cz + dz } );
                    if ( c == cells.end() )
                        continue;
                    for ( std::size_t j : c->second )
                        if ( j > i && norm( p.x[j] - p.x[i] ) < 2.05 * r )
                        {
                            const Vec3 d = p.x[j] - p.x[i];
                            p.contacts.push_back( { i, j, ( -1.0 / norm( d ) ) * d } );
                        }
                }
    }
    return cache.emplace( n, std::move( p ) ).first->second;
}

void voronoi( benchmark::State& state )
{
    const Pile& p = pile( static_cast<Index>( state.range( 0 ) ) );
    for ( auto _ : state )
    {
        const auto t0 = Clock::now();
        benchmark::DoNotOptimize( voronoiCells( p.x, p.r, &p.shape ).volume.data() );
        state.SetIterationTime( std::chrono::duration<double>( Clock::now() - t0 ).count() );
    }
    setRate( state, double( p.x.size() ), "cells/s" );
    state.counters["particles"] = double( p.x.size() );
}

void stress( benchmark::State& state )
{
    const Pile& p = pile( static_cast<Index>( state.range( 0 ) ) );
    const std::vector<double> volume( p.x.size(), 4.0 * std::sqrt( 2.0 ) * std::pow( p.r[0], 3 ) );
    for ( auto _ : state )
    {
        const auto t0 = Clock::now();
        benchmark::DoNotOptimize( granularStress( p.x, p.r, volume, p.contacts, 300 ).rves.data() );
        state.SetIterationTime( std::chrono::duration<double>( Clock::now() - t0 ).count() );
    }
    setRate( state, double( p.contacts.size() ), "contacts/s" );
    state.counters["contacts"] = double( p.contacts.size() );
}

void analysisPass( benchmark::State& state )
{
    const Pile& p = pile( static_cast<Index>( state.range( 0 ) ) );
    for ( auto _ : state )
    {
        const auto t0 = Clock::now();
        const VoronoiResult v = voronoiCells( p.x, p.r, &p.shape );
        std::size_t internal = 0;
        benchmark::DoNotOptimize( internalPackingFraction( v, p.r, 2 * p.r[0], internal ) );
        benchmark::DoNotOptimize( granularStress( p.x, p.r, v.volume, p.contacts, 300 ).rves.data() );
        state.SetIterationTime( std::chrono::duration<double>( Clock::now() - t0 ).count() );
    }
    setRate( state, double( p.x.size() ), "particles/s" );
}
} // namespace

void registerAnalysisBenchmarks()
{
    for ( auto n : sizes( { 50000 }, 2000 ) )
    {
        benchmark::RegisterBenchmark( "analysis_voronoi", voronoi )
            ->Arg( n )
            ->UseManualTime()
            ->Unit( benchmark::kMillisecond );
        benchmark::RegisterBenchmark( "analysis_stress", stress )
            ->Arg( n )
            ->UseManualTime()
            ->Unit( benchmark::kMillisecond );
        benchmark::RegisterBenchmark( "analysis_pass", analysisPass )
            ->Arg( n )
            ->UseManualTime()
            ->Unit( benchmark::kMillisecond );
    }
}
} // namespace rubble::bench
