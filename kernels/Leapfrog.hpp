#pragma once
// Kick-drift-kick leapfrog for translation and rotation (SPEC "Integration"):
//   v_{n+1/2} = v_n + (dt/2) F_n/m,   omega_{n+1/2} = omega_n + (dt/2) T_n/I     (kick)
//   x_{n+1}   = x_n + dt v_{n+1/2}                                                (drift)
//   forces F_{n+1}, T_{n+1} at x_{n+1}
//   v_{n+1}   = v_{n+1/2} + (dt/2) F_{n+1}/m, likewise omega                       (kick)
// Spheres have isotropic inertia, so d(omega)/dt = T/I exactly and no orientation is needed.
#include "core/ParticleState.hpp"

#include <type_traits>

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
    // A kick's factors for particle i, (dt/2)/m and (dt/2)/I: the two divisions, done once where a
    // pass kicks and predicts with the same dt/2 (the same values, so the same bits).
    struct Factors
    {
        double a, b;
    };
    KOKKOS_INLINE_FUNCTION Factors factors( const Index i, const double dt_half ) const
    {
        return Factors{ dt_half / m( i ), dt_half / inertia( i ) };
    }
    KOKKOS_INLINE_FUNCTION void kick( const Index i, const Factors& k ) const
    {
        for ( int d = 0; d < 3; ++d )
        {
            v( i, d ) += k.a * f( i, d );
            w( i, d ) += k.b * t( i, d );
        }
    }
    KOKKOS_INLINE_FUNCTION void kick( const Index i, const double dt_half ) const { kick( i, factors( i, dt_half ) ); }
    KOKKOS_INLINE_FUNCTION void drift( const Index i, const double dt ) const
    {
        for ( int d = 0; d < 3; ++d )
            x( i, d ) += dt * v( i, d );
    }
    // v_pred = v + (dt/2) F/m, omega likewise (k: factors(i, dt/2)); a ghost (owned = false) is
    // copied as it is.
    template <class VecView>
    KOKKOS_INLINE_FUNCTION void predict( const Index i, const Factors& k, const VecView& v_pred,
                                         const VecView& w_pred ) const
    {
        for ( int d = 0; d < 3; ++d )
        {
            v_pred( i, d ) = v( i, d ) + k.a * f( i, d );
            w_pred( i, d ) = w( i, d ) + k.b * t( i, d );
        }
    }
    template <class VecView>
    KOKKOS_INLINE_FUNCTION void predict( const Index i, const double dt_half, const bool owned, const VecView& v_pred,
                                         const VecView& w_pred ) const
    {
        predict( i, owned ? factors( i, dt_half ) : Factors{ 0.0, 0.0 }, v_pred, w_pred );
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

// The host passes below take a block of kParticleBlock particles at a time, their [n][3] arrays as
// flat arrays of 3n numbers (each component one element), so that the compiler vectorises the
// updates (it does not vectorise the per-particle form's loops of three; the 20k peer bed's fused
// pass took 0.159 -> 0.064 s per 1000 steps on 2 threads with AVX-512, docs/performance.md): each
// element gets the operations of LeapfrogParticles in the same order, so the same bits.
inline constexpr int kParticleBlock = 64;
// kick() alone takes the block form where it is compiled with AVX2 or wider (RUBBLE_NATIVE): with
// SSE2's two lanes the per-particle kick was the faster (perf leapfrog_step, 100k particles, 2
// threads: 2.8e8 against 2.5e8 particle-steps/s; with AVX-512 4.2e8). The fused pass takes it
// always (SSE2: 0.150 -> 0.088 s per 1000 steps of the 20k peer bed).
#if defined( __AVX2__ )
inline constexpr bool kKickInBlocks = true;
#else
inline constexpr bool kKickInBlocks = false;
#endif

// Whether these [n][3] arrays can be taken as flat arrays (rows of 3, no padding).
template <class... Views>
bool flatRowsOfThree( const Views&... v )
{
    return ( ( v.span_is_contiguous() && v.stride_0() == 3 && v.stride_1() == 1 ) && ... );
}

// A block's kick factors (LeapfrogParticles::factors) for its particles i0 .. i0 + len - 1, one per
// element (3 per particle).
struct BlockFactors
{
    double a[3 * kParticleBlock], b[3 * kParticleBlock];
    KOKKOS_INLINE_FUNCTION void set( const double* m, const double* inertia, Index i0, int len, double dt_half )
    {
        double am[kParticleBlock], bm[kParticleBlock];
        for ( int k = 0; k < len; ++k ) // (the divisions, vectorised)
        {
            am[k] = dt_half / m[i0 + k];
            bm[k] = dt_half / inertia[i0 + k];
        }
        for ( int k = 0; k < len; ++k )
            for ( int d = 0; d < 3; ++d )
            {
                a[3 * k + d] = am[k];
                b[3 * k + d] = bm[k];
            }
    }
};

// The state's [n][3] rows and per-particle numbers as flat arrays (where flatRowsOfThree holds).
template <class MemSpace>
struct FlatRows
{
    double *x, *v, *w, *f, *t;
    const double *m, *inertia;
    explicit FlatRows( const ParticleState<MemSpace>& p )
        : x( p.x.data() ), v( p.v.data() ), w( p.omega.data() ), f( p.force.data() ), t( p.torque.data() ),
          m( p.mass.data() ), inertia( p.inertia.data() )
    {
    }
};

// Runs body(i0, len) over particles 0 .. n - 1 in blocks of kParticleBlock (the last part-full).
template <class ExecSpace, class Body>
void forParticleBlocks( const ExecSpace& space, const char* label, const Index n, const Body& body )
{
    Kokkos::parallel_for(
        label, Kokkos::RangePolicy<ExecSpace>( space, 0, ( n + kParticleBlock - 1 ) / kParticleBlock ),
        KOKKOS_LAMBDA( const Index block ) {
            const Index i0 = block * kParticleBlock;
            body( i0, int( i0 + kParticleBlock < n ? kParticleBlock : n - i0 ) );
        } );
}

// The kick of nq elements: v += a f, w += b t.
KOKKOS_INLINE_FUNCTION void kickElements( const int nq, const double* __restrict__ a, const double* __restrict__ b,
                                          double* __restrict__ v, double* __restrict__ w, const double* __restrict__ f,
                                          const double* __restrict__ t )
{
    for ( int q = 0; q < nq; ++q )
    {
        v[q] += a[q] * f[q];
        w[q] += b[q] * t[q];
    }
}

template <class ExecSpace, class MemSpace>
void kick( const ExecSpace& space, const ParticleState<MemSpace>& p, double dt_half )
{
    const LeapfrogParticles<MemSpace> lp( p );
    if constexpr ( kKickInBlocks && std::is_same<MemSpace, Kokkos::HostSpace>::value )
        if ( flatRowsOfThree( p.v, p.omega, p.force, p.torque ) )
        {
            const FlatRows<MemSpace> r( p );
            forParticleBlocks(
                space, "rubble::Leapfrog::kick", p.numOwned(), KOKKOS_LAMBDA( const Index i0, const int len ) {
                    BlockFactors k;
                    k.set( r.m, r.inertia, i0, len, dt_half );
                    const Index q0 = 3 * i0;
                    kickElements( 3 * len, k.a, k.b, r.v + q0, r.w + q0, r.f + q0, r.t + q0 );
                } );
            return;
        }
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

// The updates of nq elements (kickDriftPredictInBlocks): with the factors per element (a, b; the
// pending kick's a_p, b_p), the element's pending kick, kick, drift, prediction and zeroing.
template <bool Predict, bool Pending>
KOKKOS_INLINE_FUNCTION void firstHalfElements( const int nq, const double dt, const double* __restrict__ a,
                                               const double* __restrict__ b, const double* __restrict__ a_p,
                                               const double* __restrict__ b_p, double* __restrict__ x,
                                               double* __restrict__ v, double* __restrict__ w, double* __restrict__ f,
                                               double* __restrict__ t, double* __restrict__ v_pred,
                                               double* __restrict__ w_pred )
{
    for ( int q = 0; q < nq; ++q )
    {
        const double fe = f[q], te = t[q];
        double ve = v[q], we = w[q];
        if ( Pending ) // (the previous step's closing kick)
        {
            ve += a_p[q] * fe;
            we += b_p[q] * te;
        }
        ve += a[q] * fe; // kick
        we += b[q] * te;
        v[q] = ve;
        w[q] = we;
        x[q] += dt * ve; // drift
        if ( Predict )
        {
            v_pred[q] = ve + a[q] * fe;
            w_pred[q] = we + b[q] * te;
        }
        f[q] = 0.0; // zero
        t[q] = 0.0;
    }
}

// The fused pass on the host (kickDriftPredict), a block of particles at a time (kParticleBlock).
template <class ExecSpace, class MemSpace, class VecView>
void kickDriftPredictInBlocks( const ExecSpace& space, const ParticleState<MemSpace>& p, double dt, bool predict,
                               const VecView& v_pred, const VecView& w_pred, double pending_dt_half )
{
    const FlatRows<MemSpace> r( p );
    double* const vp = v_pred.data();
    double* const wp = w_pred.data();
    const double dt_half = 0.5 * dt;
    const bool pending = pending_dt_half > 0.0;
    const bool same = pending_dt_half == dt_half; // (then the pending kick's factors are the kick's)
    forParticleBlocks(
        space, "rubble::Leapfrog::kickDriftPredict", p.numOwned(), KOKKOS_LAMBDA( const Index i0, const int len ) {
            BlockFactors k, k_p;
            k.set( r.m, r.inertia, i0, len, dt_half );
            if ( pending && !same )
                k_p.set( r.m, r.inertia, i0, len, pending_dt_half );
            const BlockFactors& kp = same ? k : k_p;
            const Index q0 = 3 * i0;
            const int nq = 3 * len;
            double *x = r.x + q0, *v = r.v + q0, *w = r.w + q0, *f = r.f + q0, *t = r.t + q0;
            if ( predict && pending )
                firstHalfElements<true, true>( nq, dt, k.a, k.b, kp.a, kp.b, x, v, w, f, t, vp + q0, wp + q0 );
            else if ( predict )
                firstHalfElements<true, false>( nq, dt, k.a, k.b, kp.a, kp.b, x, v, w, f, t, vp + q0, wp + q0 );
            else if ( pending )
                firstHalfElements<false, true>( nq, dt, k.a, k.b, kp.a, kp.b, x, v, w, f, t, nullptr, nullptr );
            else
                firstHalfElements<false, false>( nq, dt, k.a, k.b, kp.a, kp.b, x, v, w, f, t, nullptr, nullptr );
        } );
}

// The first half of a step in one pass over the particles: kick(dt/2), drift(dt), then — with
// predict (velocity-dependent forces) — predictVelocities(dt), then zeroForces: the same updates in
// the same order per particle as those four kernels, so the same bits, in one parallel region
// instead of four (fewer barriers on shared cores, fewer launches on a GPU, one pass over the
// state's memory; on the host in blocks: kickDriftPredictInBlocks). pending_dt_half > 0: the
// previous step's closing kick(pending_dt_half), left pending by the caller, comes first (the same
// bits as that kick's own kernel before this one).
template <class ExecSpace, class MemSpace, class VecView>
void kickDriftPredict( const ExecSpace& space, const ParticleState<MemSpace>& p, double dt, bool predict,
                       const VecView& v_pred, const VecView& w_pred, double pending_dt_half = 0.0 )
{
    const LeapfrogParticles<MemSpace> lp( p );
    const double dt_half = 0.5 * dt;
    const bool pending = pending_dt_half > 0.0; // (a kick by 0 is not a no-op: -0.0 + 0.0 is +0.0)
    bool in_blocks = false;
    if constexpr ( std::is_same<MemSpace, Kokkos::HostSpace>::value )
    {
        in_blocks = flatRowsOfThree( p.x, p.v, p.omega, p.force, p.torque ) &&
                    ( !predict || flatRowsOfThree( v_pred, w_pred ) );
        if ( in_blocks )
            kickDriftPredictInBlocks( space, p, dt, predict, v_pred, w_pred, pending_dt_half );
    }
    if ( !in_blocks )
        Kokkos::parallel_for(
            "rubble::Leapfrog::kickDriftPredict", Kokkos::RangePolicy<ExecSpace>( space, 0, p.numOwned() ),
            KOKKOS_LAMBDA( const Index i ) {
                // (The kick's and the prediction's factors are one pair of divisions, and the pending
                // kick's too where its dt/2 is this step's: 2 divisions a particle instead of 6.)
                const auto k = lp.factors( i, dt_half );
                if ( pending )
                    lp.kick( i, pending_dt_half == dt_half ? k : lp.factors( i, pending_dt_half ) );
                lp.kick( i, k );
                lp.drift( i, dt );
                if ( predict )
                    lp.predict( i, k, v_pred, w_pred );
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
