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
// The per-particle updates, shared by the separate kernels below and the fused one, so that both
// do the same arithmetic (the same bits).
template <class MemSpace>
struct LeapfrogParticles
{
    typename ParticleState<MemSpace>::Vec3View x, v, w, f, t;
    typename ParticleState<MemSpace>::ScalarView m, inertia;

    explicit LeapfrogParticles( const ParticleState<MemSpace>& p )
        : x( p.x ), v( p.v ), w( p.omega ), f( p.force ), t( p.torque ), m( p.mass ), inertia( p.inertia )
    {
    }
    KOKKOS_INLINE_FUNCTION void kick( const Index i, const double dt_half ) const
    {
        const double a = dt_half / m( i );
        const double b = dt_half / inertia( i );
        for ( int d = 0; d < 3; ++d )
        {
            v( i, d ) += a * f( i, d );
            w( i, d ) += b * t( i, d );
        }
    }
    KOKKOS_INLINE_FUNCTION void drift( const Index i, const double dt ) const
    {
        for ( int d = 0; d < 3; ++d )
            x( i, d ) += dt * v( i, d );
    }
    // v_pred = v + (dt/2) F/m, omega likewise; a ghost (owned = false) is copied as it is.
    template <class VecView>
    KOKKOS_INLINE_FUNCTION void predict( const Index i, const double dt_half, const bool owned, const VecView& v_pred,
                                         const VecView& w_pred ) const
    {
        const double a = owned ? dt_half / m( i ) : 0.0;
        const double b = owned ? dt_half / inertia( i ) : 0.0;
        for ( int d = 0; d < 3; ++d )
        {
            v_pred( i, d ) = v( i, d ) + a * f( i, d );
            w_pred( i, d ) = w( i, d ) + b * t( i, d );
        }
    }
    KOKKOS_INLINE_FUNCTION void zero( const Index i ) const
    {
        for ( int d = 0; d < 3; ++d )
        {
            f( i, d ) = 0.0;
            t( i, d ) = 0.0;
        }
    }
};

template <class ExecSpace, class MemSpace>
void kick( const ExecSpace& space, const ParticleState<MemSpace>& p, double dt_half )
{
    const LeapfrogParticles<MemSpace> lp( p );
    Kokkos::parallel_for(
        "rubble::Leapfrog::kick", Kokkos::RangePolicy<ExecSpace>( space, 0, p.numOwned() ),
        KOKKOS_LAMBDA( const Index i ) { lp.kick( i, dt_half ); } );
}

template <class ExecSpace, class MemSpace>
void drift( const ExecSpace& space, const ParticleState<MemSpace>& p, double dt )
{
    const LeapfrogParticles<MemSpace> lp( p );
    Kokkos::parallel_for(
        "rubble::Leapfrog::drift", Kokkos::RangePolicy<ExecSpace>( space, 0, p.numOwned() ),
        KOKKOS_LAMBDA( const Index i ) { lp.drift( i, dt ); } );
}

// Sets force and torque of all owned particles to zero (each force law then adds its part).
template <class ExecSpace, class MemSpace>
void zeroForces( const ExecSpace& space, const ParticleState<MemSpace>& p )
{
    const LeapfrogParticles<MemSpace> lp( p );
    Kokkos::parallel_for(
        "rubble::Leapfrog::zeroForces", Kokkos::RangePolicy<ExecSpace>( space, 0, p.numOwned() ),
        KOKKOS_LAMBDA( const Index i ) { lp.zero( i ); } );
}

// Predicted velocities at the force time for velocity-dependent forces (SPEC "Integration"):
// v_pred = v_{n+1/2} + (dt/2) F_n/m, omega_pred likewise. Call after the drift, before the
// forces are zeroed (it reads F_n). Ghost entries are copied as they are.
template <class ExecSpace, class MemSpace, class VecView>
void predictVelocities( const ExecSpace& space, const ParticleState<MemSpace>& p, double dt, const VecView& v_pred,
                        const VecView& w_pred )
{
    const LeapfrogParticles<MemSpace> lp( p );
    const Index n_owned = p.numOwned();
    const double dt_half = 0.5 * dt;
    Kokkos::parallel_for(
        "rubble::Leapfrog::predictVelocities", Kokkos::RangePolicy<ExecSpace>( space, 0, p.size() ),
        KOKKOS_LAMBDA( const Index i ) { lp.predict( i, dt_half, i < n_owned, v_pred, w_pred ); } );
}

// The first half of a step in one pass over the particles: kick(dt/2), drift(dt), then — with
// predict (velocity-dependent forces) — predictVelocities(dt), then zeroForces: the same updates in
// the same order per particle as those four kernels, so the same bits, in one parallel region
// instead of four (fewer barriers on shared cores, fewer launches on a GPU, one pass over the
// state's memory). pending_dt_half > 0: the previous step's closing kick(pending_dt_half), left
// pending by the caller, comes first (the same bits as that kick's own kernel before this one).
template <class ExecSpace, class MemSpace, class VecView>
void kickDriftPredict( const ExecSpace& space, const ParticleState<MemSpace>& p, double dt, bool predict,
                       const VecView& v_pred, const VecView& w_pred, double pending_dt_half = 0.0 )
{
    const LeapfrogParticles<MemSpace> lp( p );
    const double dt_half = 0.5 * dt;
    const bool pending = pending_dt_half > 0.0; // (a kick by 0 is not a no-op: -0.0 + 0.0 is +0.0)
    Kokkos::parallel_for(
        "rubble::Leapfrog::kickDriftPredict", Kokkos::RangePolicy<ExecSpace>( space, 0, p.numOwned() ),
        KOKKOS_LAMBDA( const Index i ) {
            if ( pending )
                lp.kick( i, pending_dt_half );
            lp.kick( i, dt_half );
            lp.drift( i, dt );
            if ( predict )
                lp.predict( i, dt_half, true, v_pred, w_pred );
            lp.zero( i );
        } );
    if ( predict && p.size() > p.numOwned() )
        Kokkos::parallel_for(
            "rubble::Leapfrog::predictGhosts", Kokkos::RangePolicy<ExecSpace>( space, p.numOwned(), p.size() ),
            KOKKOS_LAMBDA( const Index i ) { lp.predict( i, dt_half, false, v_pred, w_pred ); } );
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
