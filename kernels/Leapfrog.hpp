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
// Predicted velocities at the force time for velocity-dependent forces (SPEC "Integration"):
// v_pred = v_{n+1/2} + (dt/2) F_n/m, omega_pred likewise. Call after the drift, before the
// forces are zeroed (it reads F_n). Ghost entries are copied as they are.
template <class ExecSpace, class MemSpace, class VecView>
void predictVelocities( const ExecSpace& space, const ParticleState<MemSpace>& p, double dt, const VecView& v_pred,
                        const VecView& w_pred )
{
    auto v = p.v;
    auto w = p.omega;
    auto f = p.force;
    auto t = p.torque;
    auto m = p.mass;
    auto inertia = p.inertia;
    const Index n_owned = p.numOwned();
    Kokkos::parallel_for(
        "rubble::Leapfrog::predictVelocities", Kokkos::RangePolicy<ExecSpace>( space, 0, p.size() ),
        KOKKOS_LAMBDA( const Index i ) {
            const double a = i < n_owned ? 0.5 * dt / m( i ) : 0.0;
            const double b = i < n_owned ? 0.5 * dt / inertia( i ) : 0.0;
            for ( int d = 0; d < 3; ++d )
            {
                v_pred( i, d ) = v( i, d ) + a * f( i, d );
                w_pred( i, d ) = w( i, d ) + b * t( i, d );
            }
        } );
}

// Adds m g for a uniform external field g (e.g. the 1 g of the shaking step).
template <class ExecSpace, class MemSpace>
void addUniformField( const ExecSpace& space, const ParticleState<MemSpace>& p, const Vec3& g )
{
    auto f = p.force;
    auto m = p.mass;
    Kokkos::parallel_for(
        "rubble::Leapfrog::addUniformField", Kokkos::RangePolicy<ExecSpace>( space, 0, p.numOwned() ),
        KOKKOS_LAMBDA( const Index i ) {
            for ( int d = 0; d < 3; ++d )
                f( i, d ) += m( i ) * g[d];
        } );
}

// One kick-drift-kick step; forces() must leave F_{n+1}, T_{n+1} in p.force, p.torque.
template <class ExecSpace, class MemSpace, class Forces>
void leapfrogStep( const ExecSpace& space, const ParticleState<MemSpace>& p, double dt, Forces&& forces )
{
    kick( space, p, 0.5 * dt );
    drift( space, p, dt );
    forces();
    kick( space, p, 0.5 * dt );
}
} // namespace rubble
