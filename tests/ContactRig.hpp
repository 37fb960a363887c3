#pragma once
// A minimal time loop for contact tests: kick-drift-kick with predicted velocities, a uniform
// field and the contact solver, on the test's execution space (the same kernels as the driver).
#include "TestSpace.hpp"

#include "contact/ContactSolver.hpp"
#include "kernels/Leapfrog.hpp"
#include "kernels/Reductions.hpp"

#include "core/Random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>

namespace rubble::test
{
using State = ParticleState<MemSpace>;
using Vec3View = Kokkos::View<double* [3], MemSpace>;

// On Space (the test's by default; another host space where a test compares two).
template <class Space>
struct BasicContactRig
{
    using Mem = typename Space::memory_space;
    ParticleState<Mem> p;
    ContactSolver<Space> solver;
    Kokkos::View<double*[3], Mem> v_pred, w_pred;
    Vec3 g;
    double t = 0.0;

    BasicContactRig( const HostState& h, const ContactParams& params, const Vec3& gravity = Vec3() )
        : p( copyState<Mem>( h ) ), solver( params ), v_pred( "v_pred", h.numOwned() ),
          w_pred( "w_pred", h.numOwned() ), g( gravity )
    {
        forces( 0.0 ); // F_0; springs do not advance
    }
    void forces( double dt )
    {
        Space space;
        predictVelocities( space, p, dt, v_pred, w_pred );
        zeroForces( space, p );
        addUniformField( space, p, g );
        solver.addForces( space, p, v_pred, w_pred, t, dt );
    }
    void step( double dt )
    {
        leapfrogStep( Space(), p, dt,
                      [&]
                      {
                          t += dt;
                          forces( dt );
                      } );
    }
    HostState host() const { return copyState<Kokkos::HostSpace>( p ); }
};
using ContactRig = BasicContactRig<ExecSpace>;

// dN/dr ~ r^-3 on [r_min, r_max] (SPEC "Rubble piles"), positions uniform in a cube.
inline HostState polydisperse( Index n, double r_min, double r_max, double side, std::uint64_t seed )
{
    Random rng( seed );
    HostState h( n );
    const double a = 1.0 / ( r_min * r_min ), b = 1.0 / ( r_max * r_max );
    for ( Index i = 0; i < n; ++i )
    {
        const double r = 1.0 / std::sqrt( a - rng.uniform() * ( a - b ) ); // inverse CDF
        h.radius( i ) = r;
        h.mass( i ) = 3000.0 * 4.18879 * r * r * r;
        h.inertia( i ) = 0.4 * h.mass( i ) * r * r;
        h.id( i ) = 7 * i + 3;
        for ( int d = 0; d < 3; ++d )
            h.x( i, d ) = rng.uniform( 0.0, side );
    }
    return h;
}

// The end of `steps` steps of dt from h under the uniform field g, and the solver's statistics then.
struct RigRun
{
    HostState end;
    ContactStats stats;
};
inline RigRun runRig( const HostState& h, const ContactParams& params, const Vec3& g, int steps, double dt )
{
    ContactRig rig( h, params, g );
    for ( int k = 0; k < steps; ++k )
        rig.step( dt );
    return RigRun{ rig.host(), rig.solver.stats() };
}

// Two runs' ends have the same positions and spins, bit for bit (what runs that must not differ share).
inline void expectSameTrajectory( const HostState& a, const HostState& b, const std::string& what )
{
    for ( Index i = 0; i < a.numOwned(); ++i )
        for ( int d = 0; d < 3; ++d )
        {
            ASSERT_EQ( a.x( i, d ), b.x( i, d ) ) << what << ", particle " << i;
            ASSERT_EQ( a.omega( i, d ), b.omega( i, d ) ) << what << ", particle " << i;
        }
}

inline HostState spheres( Index n, double r, double m )
{
    HostState h( n );
    for ( Index i = 0; i < n; ++i )
    {
        h.radius( i ) = r;
        h.mass( i ) = m;
        h.inertia( i ) = 0.4 * m * r * r;
        h.id( i ) = i;
    }
    return h;
}
// An isolated, tightly packed cluster of 200 spheres with a converging flow, random velocities and
// spins: it stays in contact and builds contact history.
inline HostState packedCluster()
{
    const Index n = 200;
    Random rng( 12 );
    HostState h( n );
    for ( Index i = 0; i < n; ++i )
    {
        const double r = rng.uniform( 0.39, 0.41 );
        h.radius( i ) = r;
        h.mass( i ) = 2000.0 * 4.18879 * r * r * r;
        h.inertia( i ) = 0.4 * h.mass( i ) * r * r;
        h.id( i ) = 100 + 3 * i;
        h.x( i, 0 ) = ( i % 6 ) * 0.83 + rng.uniform( -0.005, 0.005 );
        h.x( i, 1 ) = ( ( i / 6 ) % 6 ) * 0.83 + rng.uniform( -0.005, 0.005 );
        h.x( i, 2 ) = ( i / 36 ) * 0.83 + rng.uniform( -0.005, 0.005 );
        for ( int d = 0; d < 3; ++d )
        {
            // Converging flow (about the block's centre) plus noise: the cluster stays in contact.
            const double c = d < 2 ? 2.075 : 2.3;
            h.v( i, d ) = -0.1 * ( h.x( i, d ) - c ) + rng.uniform( -0.005, 0.005 );
            h.omega( i, d ) = rng.uniform( -0.5, 0.5 );
        }
    }
    return h;
}
} // namespace rubble::test
