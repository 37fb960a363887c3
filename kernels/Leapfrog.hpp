#pragma once
// Kick-drift-kick leapfrog for translation and rotation (SPEC "Integration"):
//   v_{n+1/2} = v_n + (dt/2) F_n/m,   omega_{n+1/2} = omega_n + (dt/2) T_n/I     (kick)
//   x_{n+1}   = x_n + dt v_{n+1/2}                                                (drift)
//   forces F_{n+1}, T_{n+1} at x_{n+1}
//   v_{n+1}   = v_{n+1/2} + (dt/2) F_{n+1}/m, likewise omega                       (kick)
// Spheres have isotropic inertia, so d(omega)/dt = T/I exactly and no orientation is needed.
#include "core/ParticleState.hpp"

namespace rubble
{
template <class ExecSpace, class MemSpace>
void kick( const ExecSpace& space, const ParticleState<MemSpace>& p, double dt_half )
{
    auto v = p.v;
    auto w = p.omega;
    auto f = p.force;
    auto t = p.torque;
    auto m = p.mass;
    auto inertia = p.inertia;
    Kokkos::parallel_for(
        "rubble::Leapfrog::kick", Kokkos::RangePolicy<ExecSpace>( space, 0, p.numOwned() ),
        KOKKOS_LAMBDA( const Index i ) {
            const double a = dt_half / m( i );
            const double b = dt_half / inertia( i );
            for ( int d = 0; d < 3; ++d )
            {
                v( i, d ) += a * f( i, d );
                w( i, d ) += b * t( i, d );
            }
        } );
}

template <class ExecSpace, class MemSpace>
void drift( const ExecSpace& space, const ParticleState<MemSpace>& p, double dt )
{
    auto x = p.x;
    auto v = p.v;
    Kokkos::parallel_for(
        "rubble::Leapfrog::drift", Kokkos::RangePolicy<ExecSpace>( space, 0, p.numOwned() ),
        KOKKOS_LAMBDA( const Index i ) {
            for ( int d = 0; d < 3; ++d )
                x( i, d ) += dt * v( i, d );
        } );
}

// Sets force and torque of all owned particles to zero (each force law then adds its part).
template <class ExecSpace, class MemSpace>
void zeroForces( const ExecSpace& space, const ParticleState<MemSpace>& p )
{
    auto f = p.force;
    auto t = p.torque;
    Kokkos::parallel_for(
        "rubble::Leapfrog::zeroForces", Kokkos::RangePolicy<ExecSpace>( space, 0, p.numOwned() ),
        KOKKOS_LAMBDA( const Index i ) {
            for ( int d = 0; d < 3; ++d )
            {
                f( i, d ) = 0.0;
                t( i, d ) = 0.0;
            }
        } );
}
} // namespace rubble
