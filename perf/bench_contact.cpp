// Contact benchmarks on dense packings (the full model: normal, tangential, twisting, rolling):
// the force kernel (contacts/s), a whole contact-only step (particle-steps/s), the neighbour build
// (particles/s), and the memory per particle (state + lists + history).
#include "BenchSupport.hpp"

#include "contact/ContactSolver.hpp"
#include "core/Random.hpp"
#include "kernels/Leapfrog.hpp"

#include <chrono>
#include <cmath>
#include <string>

namespace rubble::bench
{
namespace
{
using Clock = std::chrono::steady_clock;

// Monodisperse: a jittered simple-cubic bed, spacing 1.998 r, so each sphere touches ~6
// neighbours (a settled random bed has ~4-6). Polydisperse (PP1-like, r in [4, 32]/8, dN/dr ~ r^-3):
// random positions in a box sized for ~5 contacts per sphere.
HostState packing( Index n, bool poly )
{
    Random rng( 42 );
    HostState h( n );
    const Index side = static_cast<Index>( std::ceil( std::cbrt( double( n ) ) ) );
    double vol = 0;
    for ( Index i = 0; i < n; ++i )
    {
        double r = 1.0;
        if ( poly )
        {
            const double a = 1.0 / 0.25, b = 1.0 / 16.0; // r in [0.5, 4]
            r = 1.0 / std::sqrt( a - rng.uniform() * ( a - b ) );
        }
        h.radius( i ) = r;
        h.mass( i ) = 3000.0 * 4.18879 * r * r * r;
        h.inertia( i ) = 0.4 * h.mass( i ) * r * r;
        h.id( i ) = i;
        vol += 4.18879 * r * r * r;
        const Index ix = i % side, iy = ( i / side ) % side, iz = i / ( side * side );
        h.x( i, 0 ) = 1.998 * ix + rng.uniform( -1e-3, 1e-3 );
        h.x( i, 1 ) = 1.998 * iy + rng.uniform( -1e-3, 1e-3 );
        h.x( i, 2 ) = 1.998 * iz + rng.uniform( -1e-3, 1e-3 );
        for ( int d = 0; d < 3; ++d )
        {
            h.v( i, d ) = rng.uniform( -1e-4, 1e-4 );
            h.omega( i, d ) = rng.uniform( -1e-4, 1e-4 );
        }
    }
    if ( poly )
    {
        // Random placement at a volume fraction of ~0.55 (overlapping random spheres).
        const double box = std::cbrt( vol / 0.55 );
        for ( Index i = 0; i < n; ++i )
            for ( int d = 0; d < 3; ++d )
                h.x( i, d ) = rng.uniform( 0.0, box );
    }
    return h;
}

// scatter: contact.force_sum = "scatter" (no per-pair forces kept: no analysis reads them).
ContactParams nominal( bool scatter )
{
    ContactParams p;
    p.material.k_n = 1e7;
    p.scatter = scatter;
    p.keep_pair_forces = !scatter;
    return p;
}

struct Setup
{
    ParticleState<Mem> p;
    ContactSolver<Exec> solver;
    Kokkos::View<double*[3], Mem> vp, wp;
    Setup( Index n, bool poly, bool scatter = false )
        : p( copyState<Mem>( packing( n, poly ) ) ), solver( nominal( scatter ) ), vp( "vp", n ), wp( "wp", n )
    {
        Kokkos::deep_copy( vp, p.v );
        Kokkos::deep_copy( wp, p.omega );
        solver.addForces( Exec(), p, vp, wp, 0.0, 0.0 );
    }
};

void contactForces( benchmark::State& state, bool scatter )
{
    Setup s( static_cast<Index>( state.range( 0 ) ), state.range( 1 ) != 0, scatter );
    Exec space;
    for ( auto _ : state )
    {
        space.fence();
        const auto t0 = Clock::now();
        s.solver.addForces( space, s.p, s.vp, s.wp, 0.0, 1e-3 ); // no rebuild: nothing moved
        space.fence();
        state.SetIterationTime( std::chrono::duration<double>( Clock::now() - t0 ).count() );
    }
    const auto& st = s.solver.stats();
    setRate( state, double( st.pair_contacts ), "contacts/s" );
    state.counters["coordination"] = 2.0 * double( st.pair_contacts ) / double( s.p.numOwned() );
    state.counters["candidates_per_particle"] = double( st.candidate_pairs ) / double( s.p.numOwned() );
}

void contactStep( benchmark::State& state, bool scatter )
{
    Setup s( static_cast<Index>( state.range( 0 ) ), state.range( 1 ) != 0, scatter );
    Exec space;
    const double dt = 1e-3;
    for ( auto _ : state )
    {
        space.fence();
        const auto t0 = Clock::now();
        leapfrogStep( space, s.p, dt,
                      [&]
                      {
                          predictVelocities( space, s.p, dt, s.vp, s.wp );
                          zeroForces( space, s.p );
                          s.solver.addForces( space, s.p, s.vp, s.wp, 0.0, dt );
                      } );
        space.fence();
        state.SetIterationTime( std::chrono::duration<double>( Clock::now() - t0 ).count() );
    }
    setRate( state, double( s.p.numOwned() ), "particle-steps/s" );
    state.counters["builds"] = double( s.solver.stats().builds );
    // State fields + predicted velocities + per-slot data (ids, history, outputs, lists).
    const double slot_bytes = sizeof( ContactKey ) + sizeof( ContactHistory ) + sizeof( ContactResult ) +
                              2 * sizeof( Index ) /* i, j */ + sizeof( Index ) /* reverse */ + 1;
    state.counters["bytes_per_particle"] =
        double( bytesPerParticle() ) + 48.0 + 3 * sizeof( Index ) +
        slot_bytes * double( s.solver.stats().candidate_pairs ) / double( s.p.numOwned() );
}

void neighbourBuild( benchmark::State& state )
{
    Setup s( static_cast<Index>( state.range( 0 ) ), state.range( 1 ) != 0 );
    Exec space;
    for ( auto _ : state )
    {
        s.solver.invalidate();
        space.fence();
        const auto t0 = Clock::now();
        s.solver.addForces( space, s.p, s.vp, s.wp, 0.0, 0.0 ); // build + one evaluation
        space.fence();
        state.SetIterationTime( std::chrono::duration<double>( Clock::now() - t0 ).count() );
    }
    setRate( state, double( s.p.numOwned() ), "particles/s (build + 1 evaluation)" );
}
} // namespace

void registerContactBenchmarks()
{
    for ( auto n : sizes( { 20000, 100000 }, 1000 ) )
        for ( int poly : { 0, 1 } )
        {
            // The default force sum (the gather) and contact.force_sum = "scatter" (_scatter).
            for ( bool scatter : { false, true } )
            {
                const std::string sum = scatter ? "_scatter" : "";
                benchmark::RegisterBenchmark( ( "contact_forces" + sum ).c_str(), contactForces, scatter )
                    ->Args( { n, poly } )
                    ->ArgNames( { "n", "poly" } )
                    ->UseManualTime()
                    ->Unit( benchmark::kMillisecond );
                // The polydisperse set is random and overlapping (not settled: that needs the
                // builder), so only its static costs are measured; a step would measure its explosion.
                if ( !poly )
                    benchmark::RegisterBenchmark( ( "contact_step" + sum ).c_str(), contactStep, scatter )
                        ->Args( { n, poly } )
                        ->ArgNames( { "n", "poly" } )
                        ->UseManualTime()
                        ->Unit( benchmark::kMillisecond );
            }
            benchmark::RegisterBenchmark( "neighbour_build", neighbourBuild )
                ->Args( { n, poly } )
                ->ArgNames( { "n", "poly" } )
                ->UseManualTime()
                ->Unit( benchmark::kMillisecond );
        }
}
} // namespace rubble::bench
