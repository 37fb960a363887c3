// Direct-sum self-gravity and the leapfrog, against laws: Newton's law for a pair, the third law
// (zero net force), the shell theorem outside a uniform ball, a circular two-body orbit's period,
// energy conservation, and bitwise agreement between execution spaces.
#include "TestSpace.hpp"

#include "core/Random.hpp"
#include "core/Units.hpp"
#include "kernels/Leapfrog.hpp"
#include "kernels/Reductions.hpp"
#include "tree/DirectGravity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <tuple>
#include <vector>

using namespace rubble;
using State = ParticleState<test::MemSpace>;
using AccView = Kokkos::View<double* [3], test::MemSpace>;
using PhiView = Kokkos::View<double*, test::MemSpace>;

namespace
{
HostState uniformBall( Index n, double big_r, double r, double total_mass, std::uint64_t seed )
{
    Random rng( seed );
    HostState h( n );
    for ( Index i = 0; i < n; )
    {
        const double x = rng.uniform( -big_r, big_r ), y = rng.uniform( -big_r, big_r ),
                     z = rng.uniform( -big_r, big_r );
        if ( x * x + y * y + z * z > big_r * big_r )
            continue;
        h.x( i, 0 ) = x;
        h.x( i, 1 ) = y;
        h.x( i, 2 ) = z;
        h.radius( i ) = r;
        h.mass( i ) = total_mass / double( n );
        h.inertia( i ) = 0.4 * h.mass( i ) * r * r;
        h.id( i ) = i;
        ++i;
    }
    return h;
}

void forces( const State& s, const AccView& acc, const PhiView& phi )
{
    zeroForces( test::ExecSpace(), s );
    directGravity( test::ExecSpace(), s, acc, phi );
    addGravityForce( test::ExecSpace(), s, acc );
}
} // namespace

TEST( DirectGravity, PairFollowsNewtonAndSofteningIsContinuous )
{
    HostState h( 2 );
    h.x( 1, 0 ) = 100.0;
    h.mass( 0 ) = 1e9;
    h.mass( 1 ) = 3e9;
    h.radius( 0 ) = h.radius( 1 ) = 10.0;
    State s = copyState<test::MemSpace>( h );
    AccView acc( "acc", 2 );
    PhiView phi( "phi", 2 );
    directGravity( test::ExecSpace(), s, acc, phi );
    auto a = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), acc );
    auto p = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), phi );
    // Exact up to the few roundings of 1/d^3: relative 1e-14.
    EXPECT_NEAR( a( 0, 0 ), units::G * 3e9 / 1e4, 1e-14 * units::G * 3e9 / 1e4 );
    EXPECT_NEAR( a( 1, 0 ), -units::G * 1e9 / 1e4, 1e-14 * units::G * 1e9 / 1e4 );
    EXPECT_NEAR( p( 0 ), -units::G * 3e9 / 100.0, 1e-14 * units::G * 3e9 / 100.0 );
    // Inside the smaller radius the field is that of a uniform ball; at d = s both forms agree.
    GravityLaw law;
    Vec3 a_in, a_out;
    double phi_in = 0, phi_out = 0;
    law.accumulate( Vec3( 10.0 * ( 1 - 1e-12 ), 0, 0 ), 1e9, 10.0, a_in, phi_in );
    law.accumulate( Vec3( 10.0, 0, 0 ), 1e9, 10.0, a_out, phi_out );
    EXPECT_NEAR( a_in.x, a_out.x, 1e-10 * a_out.x );
    EXPECT_NEAR( phi_in, phi_out, 1e-10 * std::abs( phi_out ) );
    Vec3 a0;
    double phi0 = 0;
    law.accumulate( Vec3( 0, 0, 0 ), 1e9, 10.0, a0, phi0 ); // coincident centres: finite
    EXPECT_EQ( a0.x, 0.0 );
    EXPECT_NEAR( phi0, -1.5 * units::G * 1e9 / 10.0, 1e-14 );
}

TEST( GravityLaw, BranchFreeFormIsTheSameLaw )
{
    // softenedPairTerm (the tree's vector loops) against accumulate (direct sum) inside the
    // softening length, at it and outside, to round-off; and the self mask adds nothing.
    const GravityLaw law;
    const double m = 3e9, s = 10.0;
    for ( double d : { 0.5, 3.0, 9.999, 10.0, 10.001, 25.0, 1e4 } )
    {
        const Vec3 dx( 0.6 * d, -0.48 * d, 0.64 * d ); // |dx| = d
        Vec3 a;
        double ph = 0;
        law.accumulate( dx, m, s, a, ph );
        double ax = 0, ay = 0, az = 0, pb = 0;
        softenedPairTerm( dx.x, dx.y, dx.z, s, law.G * m, false, ax, ay, az, pb );
        EXPECT_NEAR( ax, a.x, 1e-13 * std::abs( a.x ) ) << "d = " << d;
        EXPECT_NEAR( ay, a.y, 1e-13 * std::abs( a.y ) ) << "d = " << d;
        EXPECT_NEAR( az, a.z, 1e-13 * std::abs( a.z ) ) << "d = " << d;
        EXPECT_NEAR( pb, ph, 1e-13 * std::abs( ph ) ) << "d = " << d;
    }
    double ax = 0, ay = 0, az = 0, pb = 0;
    softenedPairTerm( 0, 0, 0, s, law.G * m, true, ax, ay, az, pb );
    EXPECT_EQ( ax, 0.0 );
    EXPECT_EQ( pb, 0.0 );
}

TEST( DirectGravity, NetForceVanishesAndShellTheoremHoldsOutside )
{
    const Index n = 2000;
    const double big_r = 500.0, mass = 5e11;
    HostState h = uniformBall( n, big_r, 5.0, mass, 7 );
    // Probe particles of negligible mass on a ring at 3 R.
    const Index probes = 8;
    HostState all( n + probes );
    for ( Index i = 0; i < n; ++i )
    {
        for ( int d = 0; d < 3; ++d )
            all.x( i, d ) = h.x( i, d );
        all.mass( i ) = h.mass( i );
        all.radius( i ) = h.radius( i );
    }
    for ( Index k = 0; k < probes; ++k )
    {
        const double ang = 2 * units::pi * k / probes;
        all.x( n + k, 0 ) = 3 * big_r * std::cos( ang );
        all.x( n + k, 1 ) = 3 * big_r * std::sin( ang );
        all.mass( n + k ) = 1e-6;
        all.radius( n + k ) = 1.0;
    }
    State s = copyState<test::MemSpace>( all );
    AccView acc( "acc", n + probes );
    PhiView phi( "phi", n + probes );
    directGravity( test::ExecSpace(), s, acc, phi );
    auto a = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), acc );
    double fsum[3] = { 0, 0, 0 }, fscale = 0;
    for ( Index i = 0; i < n + probes; ++i )
        for ( int d = 0; d < 3; ++d )
        {
            fsum[d] += all.mass( i ) * a( i, d );
            fscale += std::abs( all.mass( i ) * a( i, d ) );
        }
    // Third law: pair forces cancel to round-off (1e-13 of the summed magnitudes).
    for ( int d = 0; d < 3; ++d )
        EXPECT_LT( std::abs( fsum[d] ), 1e-13 * fscale );
    // Outside the ball the field is GM/r^2 up to the discreteness of 2000 random points: the
    // centre of mass of N random points is off by ~R/sqrt(N) ~ 0.02 R, and the quadrupole noise is
    // smaller still at 3R; 1% bounds both.
    for ( Index k = 0; k < probes; ++k )
    {
        const double g =
            std::sqrt( a( n + k, 0 ) * a( n + k, 0 ) + a( n + k, 1 ) * a( n + k, 1 ) + a( n + k, 2 ) * a( n + k, 2 ) );
        EXPECT_NEAR( g, units::G * mass / ( 9 * big_r * big_r ), 0.01 * units::G * mass / ( 9 * big_r * big_r ) );
    }
}

TEST( Leapfrog, CircularTwoBodyOrbitKeepsItsPeriod )
{
    // Two equal masses m at separation d on a circular orbit: T = 2 pi sqrt(d^3 / (2 G m)).
    const double m = 1e12, d = 1000.0;
    const double period = 2 * units::pi * std::sqrt( d * d * d / ( 2 * units::G * m ) );
    const double v = 0.5 * std::sqrt( 2 * units::G * m / d );
    HostState h( 2 );
    h.x( 0, 0 ) = -0.5 * d;
    h.x( 1, 0 ) = 0.5 * d;
    h.v( 0, 1 ) = -v;
    h.v( 1, 1 ) = v;
    for ( Index i = 0; i < 2; ++i )
    {
        h.mass( i ) = m;
        h.radius( i ) = 1.0;
        h.inertia( i ) = 0.4 * m;
    }
    State s = copyState<test::MemSpace>( h );
    AccView acc( "acc", 2 );
    PhiView phi( "phi", 2 );
    const int steps_per_orbit = 1000;
    const double dt = period / steps_per_orbit;
    forces( s, acc, phi );
    // Accumulate the phase of particle 1 and find when it completes 10 turns.
    double phase = 0.0, prev = 0.0, t = 0.0, t_cross = 0.0;
    auto x = Kokkos::create_mirror_view( s.x );
    for ( int k = 0; k < 10 * steps_per_orbit + 100 && t_cross == 0.0; ++k )
    {
        kick( test::ExecSpace(), s, 0.5 * dt );
        drift( test::ExecSpace(), s, dt );
        forces( s, acc, phi );
        kick( test::ExecSpace(), s, 0.5 * dt );
        t += dt;
        Kokkos::deep_copy( x, s.x );
        const double ang = std::atan2( x( 1, 1 ) - x( 0, 1 ), x( 1, 0 ) - x( 0, 0 ) );
        double dphi = ang - prev;
        if ( dphi < -units::pi )
            dphi += 2 * units::pi;
        const double before = phase;
        phase += dphi;
        prev = ang;
        if ( before < 20 * units::pi && phase >= 20 * units::pi )
            t_cross = t - dt * ( phase - 20 * units::pi ) / dphi; // linear interpolation of the crossing
    }
    ASSERT_GT( t_cross, 0.0 );
    // Leapfrog's phase error per orbit is ~(omega dt)^2/24 = 1.6e-6: the 1e-4 bound of the issue
    // holds with margin, and a wrong kick (e.g. a full dt) breaks it by orders of magnitude.
    EXPECT_NEAR( t_cross / ( 10 * period ), 1.0, 1e-4 );
}

TEST( Leapfrog, EnergyAndMomentumOfACloud )
{
    // A cold cloud (no overlaps initially) collapsing for a third of its free-fall time.
    const Index n = 300;
    const double big_r = 300.0, mass = 1e11;
    // Radius 10 m: pairs closer than 10 m feel the smooth interior field, so no encounter is
    // faster than sqrt(s^3/(G m)) ~ 210 s, while dt ~ 0.7 s.
    HostState h = uniformBall( n, big_r, 10.0, mass, 8 );
    State s = copyState<test::MemSpace>( h );
    AccView acc( "acc", n );
    PhiView phi( "phi", n );
    const double rho = mass / ( 4.0 / 3.0 * units::pi * big_r * big_r * big_r );
    const double t_ff = std::sqrt( 3 * units::pi / ( 32 * units::G * rho ) );
    const double dt = t_ff / 3000.0;
    forces( s, acc, phi );
    const double e0 =
        computeMoments( test::ExecSpace(), s ).kineticEnergy() + potentialEnergy( test::ExecSpace(), s, phi );
    for ( int k = 0; k < 1000; ++k )
    {
        kick( test::ExecSpace(), s, 0.5 * dt );
        drift( test::ExecSpace(), s, dt );
        forces( s, acc, phi );
        kick( test::ExecSpace(), s, 0.5 * dt );
    }
    const Moments mom = computeMoments( test::ExecSpace(), s );
    const double e1 = mom.kineticEnergy() + potentialEnergy( test::ExecSpace(), s, phi );
    // Second-order scheme far from close encounters: relative drift well below 1e-6 (measured ~1e-9).
    EXPECT_LT( std::abs( e1 - e0 ) / std::abs( e0 ), 1e-6 );
    EXPECT_GT( mom.ke_trans, 0.0 );
    // Momentum starts at zero and pair forces cancel: it stays at round-off of the momentum scale.
    const double p_scale = std::sqrt( 2 * mom.ke_trans * mass );
    EXPECT_LT( norm( mom.momentum() ), 1e-12 * p_scale );
}

// The run's step fuses kick, drift, the predicted velocities and the zeroing into one kernel
// (kickDriftPredict), with the last step's closing kick where it was left pending; on the host it
// and kick take blocks of particles as flat arrays (vector lanes). Both must give the bits of the
// per-particle updates (LeapfrogParticles, one particle at a time on the host), ghosts included,
// with a block left part-full (226 owned particles: 3 blocks of 64 and 34).
TEST( Leapfrog, FusedFirstHalfGivesThePerParticleBits )
{
    const Index n = 257, n_ghost = 31, n_owned = n - n_ghost;
    HostState h = uniformBall( n, 100.0, 1.0, 1e9, 21 );
    Random rng( 5 );
    for ( Index i = 0; i < n; ++i )
    {
        h.mass( i ) *= rng.uniform( 0.5, 2.0 );
        h.inertia( i ) *= rng.uniform( 0.5, 2.0 );
        for ( int d = 0; d < 3; ++d )
        {
            h.v( i, d ) = rng.uniform( -1, 1 );
            h.omega( i, d ) = rng.uniform( -0.1, 0.1 );
            h.force( i, d ) = rng.uniform( -1e6, 1e6 );
            h.torque( i, d ) = rng.uniform( -1e6, 1e6 );
        }
    }
    const double dt = 0.37;
    using HostVec = Kokkos::View<double* [3], Kokkos::HostSpace>;
    for ( const double pending : { 0.0, 0.29, 0.5 * dt } ) // (none, its own factors, the step's factors)
        for ( const bool predict : { true, false } )
        {
            // The reference: one particle at a time.
            HostState r = copyState<Kokkos::HostSpace>( h );
            r.resize( n_owned, n_ghost );
            HostVec vr( "vr", n ), wr( "wr", n );
            const LeapfrogParticles<Kokkos::HostSpace> lp( r );
            for ( Index i = 0; i < n_owned; ++i )
            {
                if ( pending > 0 )
                    lp.kick( i, pending );
                lp.kick( i, 0.5 * dt );
                lp.drift( i, dt );
                if ( predict )
                    lp.predict( i, 0.5 * dt, true, vr, wr );
                lp.zero( i );
            }
            for ( Index i = n_owned; predict && i < n; ++i )
                lp.predict( i, 0.5 * dt, false, vr, wr );
            // The separate kernels and the fused one (the last rows ghosts: the same data in all).
            State a = copyState<test::MemSpace>( h ), b = copyState<test::MemSpace>( h );
            a.resize( n_owned, n_ghost );
            b.resize( n_owned, n_ghost );
            AccView va( "va", n ), wa( "wa", n ), vb( "vb", n ), wb( "wb", n );
            if ( pending > 0 )
                kick( test::ExecSpace(), a, pending );
            kick( test::ExecSpace(), a, 0.5 * dt );
            drift( test::ExecSpace(), a, dt );
            if ( predict )
                predictVelocities( test::ExecSpace(), a, dt, va, wa );
            zeroForces( test::ExecSpace(), a );
            kickDriftPredict( test::ExecSpace(), b, dt, predict, vb, wb, pending );
            const std::vector<std::tuple<HostVec, AccView, AccView>> fields = { { r.x, a.x, b.x },
                                                                                { r.v, a.v, b.v },
                                                                                { r.omega, a.omega, b.omega },
                                                                                { vr, va, vb },
                                                                                { wr, wa, wb },
                                                                                { r.force, a.force, b.force },
                                                                                { r.torque, a.torque, b.torque } };
            for ( const auto& [ur, ua, ub] : fields )
            {
                auto ha = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), ua );
                auto hb = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), ub );
                for ( Index i = 0; i < n; ++i )
                    for ( int d = 0; d < 3; ++d )
                    {
                        ASSERT_EQ( ur( i, d ), ha( i, d ) ) << ua.label() << " (separate kernels) of particle " << i
                                                            << ", predict " << predict << ", pending " << pending;
                        ASSERT_EQ( ur( i, d ), hb( i, d ) ) << ub.label() << " (fused) of particle " << i
                                                            << ", predict " << predict << ", pending " << pending;
                    }
            }
        }
}

#if defined( KOKKOS_ENABLE_SERIAL )
TEST( DirectGravity, BitwiseSameOnSerialAndThisSpace )
{
    const Index n = 500;
    HostState h = uniformBall( n, 200.0, 2.0, 1e10, 9 );
    State s = copyState<test::MemSpace>( h );
    AccView acc( "acc", n );
    PhiView phi( "phi", n );
    directGravity( test::ExecSpace(), s, acc, phi );
    HostState hs = h;
    Kokkos::View<double* [3], Kokkos::HostSpace> acc_s( "acc_s", n );
    Kokkos::View<double*, Kokkos::HostSpace> phi_s( "phi_s", n );
    directGravity( Kokkos::Serial(), hs, acc_s, phi_s );
    auto a = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), acc );
    for ( Index i = 0; i < n; ++i )
        for ( int d = 0; d < 3; ++d )
        {
            // Host spaces: bitwise (each particle sums its sources in index order). A GPU may
            // contract a*b+c into FMAs, so there agreement is to round-off.
            if ( std::is_same<test::MemSpace, Kokkos::HostSpace>::value )
                ASSERT_EQ( a( i, d ), acc_s( i, d ) );
            else
                ASSERT_NEAR( a( i, d ), acc_s( i, d ), 1e-12 * std::abs( acc_s( i, d ) ) + 1e-300 );
        }
}
#endif
