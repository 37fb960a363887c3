// Frame indifference of the contact springs (issue 13; SPEC "Contact"): stored tangential and
// rolling springs turn with their pair, so a pair or a cluster moved as a rigid body carries its
// forces with it, and a whole cluster turned by R evolves as R applied to the unturned one.
#include "ContactRig.hpp"

#include "core/Units.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace rubble;
using namespace rubble::test;

TEST( Contact, TangentialSpringTurnsWithARigidlyRotatingPair )
{
    // Frame indifference: a pressed pair with a loaded tangential spring, turned rigidly by 90 deg
    // about an axis normal to the contact (velocities v = Omega x r, spins Omega: u_t = 0). The
    // spring must turn with the pair; left fixed in space it would end up along the normal.
    ContactMaterial mat;
    mat.k_n = 1e6;
    const SpringDashpotSlider model( mat );
    const double r = 0.5, m = 10.0, x = 1e-3, d = 2 * r - x, big_omega = 0.5;
    const double delta0 = 1e-4; // k_S delta0 = 29 N < mu_S k_N x = 1000 N: sticks
    ContactHistory h;
    h.delta_s = Vec3( 0, delta0, 0 ); // tangent to the rotation at theta = 0
    const int steps = 2000;
    const double dt = 0.5 * units::pi / big_omega / steps;
    ContactResult out;
    for ( int k = 1; k <= steps; ++k )
    {
        const double th = big_omega * dt * k;
        const Vec3 e( std::cos( th ), std::sin( th ), 0 ), w( 0, 0, big_omega );
        const Vec3 xi = -0.5 * d * e, xj = 0.5 * d * e;
        const ContactPoint c = pairContact( xi, xj, r, r, m, m, cross( w, xi ), cross( w, xj ), w, w );
        ASSERT_LT( norm( c.v_c - dot( c.v_c, c.n ) * c.n ), 1e-12 );
        out = model.evaluate( c, dt, h );
    }
    // At 90 deg the spring points along -x: F_S = k_S delta0 (-1, 0, 0); F_N is along +-y.
    EXPECT_NEAR( out.force_i.x, -mat.kS() * delta0, 1e-9 * mat.kS() * delta0 );
    EXPECT_NEAR( h.delta_s.x, -delta0, 1e-9 * delta0 );
    EXPECT_NEAR( h.delta_s.y, 0.0, 1e-9 * delta0 );
}

namespace
{
// The exact rigid rotation of v about the unit axis k by angle a (written out here, independent of
// the kernel's helpers).
Vec3 rigidlyRotated( const Vec3& v, const Vec3& k, double a )
{
    return std::cos( a ) * v + std::sin( a ) * cross( k, v ) + ( ( 1.0 - std::cos( a ) ) * dot( k, v ) ) * k;
}

struct SpunPair
{
    double max_err_s = 0, max_err_r = 0; // largest |delta - R delta_0| / |delta_0| over the run
    double slip = 0;                     // largest change of |delta_S| / |delta_S,0|
};

// A pressed pair with loaded tangential and rolling springs moved as one rigid body: turned about
// its centre by Omega (velocities Omega x r, spins Omega, so u_t = 0 and omega_R = 0) for `turns`
// turns in `steps_per_turn` steps each. A frame-indifferent update keeps each spring at R(Omega t)
// times its start.
SpunPair spinRigidPair( const Vec3& axis, int turns, int steps_per_turn, bool pair_frame )
{
    ContactMaterial mat;
    mat.k_n = 1e6;
    mat.spring_frame_pair = pair_frame;
    const SpringDashpotSlider model( mat );
    const double r = 0.5, m = 10.0, x = 1e-3, d = 2 * r - x, big_omega = 0.5;
    const Vec3 e0( 1, 0, 0 ), k = ( 1.0 / norm( axis ) ) * axis, w = big_omega * k;
    // k_S |delta_S| = 29 N < mu_S k_N x = 1000 N; k_R |delta_R| = 16 N m < mu_R beta R k_N x = 131 N m.
    const Vec3 ds0( 0, 6e-5, 8e-5 ), dr0( 0, -1e-3, 0 );
    ContactHistory h;
    h.delta_s = ds0;
    h.delta_r = dr0;
    h.normal_prev = e0;
    const double dt = 2 * units::pi / big_omega / steps_per_turn;
    SpunPair out;
    for ( int s = 1; s <= turns * steps_per_turn; ++s )
    {
        const double a = big_omega * dt * s;
        const Vec3 e = rigidlyRotated( e0, k, a );
        const Vec3 xi = -0.5 * d * e, xj = 0.5 * d * e;
        const ContactPoint c = pairContact( xi, xj, r, r, m, m, cross( w, xi ), cross( w, xj ), w, w );
        model.evaluate( c, dt, h );
        out.max_err_s = std::max( out.max_err_s, norm( h.delta_s - rigidlyRotated( ds0, k, a ) ) / norm( ds0 ) );
        out.max_err_r = std::max( out.max_err_r, norm( h.delta_r - rigidlyRotated( dr0, k, a ) ) / norm( dr0 ) );
        out.slip = std::max( out.slip, std::abs( norm( h.delta_s ) / norm( ds0 ) - 1.0 ) );
    }
    return out;
}
} // namespace

TEST( Contact, StuckSpringsTurnWithAPairSpinningAboutItsLineOfCentres )
{
    // SPEC "Contact": the springs turn about n by the pair's mean spin. Spun about the line of
    // centres (the normal never changes, u_t = 0), the pair's frame turns at Omega: F_S and M_R
    // must follow it exactly; nothing slips. contact.spring_frame = "normal" leaves them fixed.
    const int turns = 3;
    const SpunPair pair = spinRigidPair( Vec3( 1, 0, 0 ), turns, 1000, true );
    EXPECT_LT( pair.max_err_s, 1e-6 * turns );
    EXPECT_LT( pair.max_err_r, 1e-6 * turns );
    EXPECT_LT( pair.slip, 1e-12 );
    const SpunPair legacy = spinRigidPair( Vec3( 1, 0, 0 ), turns, 1000, false );
    EXPECT_GT( legacy.max_err_s, 1.9 ); // half a turn later the spring points the other way
}

TEST( Contact, StuckSpringsFollowAnObliqueRigidRotationToSecondOrder )
{
    // A general rigid rotation moves the normal and turns the pair about it: the turn that takes
    // n_prev to n composed with the turn about n by Omega.n dt is the rigid rotation to second
    // order per step; over a fixed number of turns the error falls as dt^2 (measured: 6.3e-5 at
    // 500 steps per turn, 4.0e-6 at 2000). A spin-up takes ~3e4 steps per turn. The "normal"
    // update is off by O(1).
    const Vec3 axis( 0.6, 0.3, 0.74 ); // Omega.n = 0.6 |Omega| / |axis|: both parts of the turn matter
    const SpunPair coarse = spinRigidPair( axis, 2, 500, true );
    const SpunPair fine = spinRigidPair( axis, 2, 2000, true );
    EXPECT_LT( fine.max_err_s, 1e-3 );
    EXPECT_LT( fine.max_err_s, 0.1 * coarse.max_err_s );
    EXPECT_LT( fine.max_err_r, 0.1 * coarse.max_err_r );
    EXPECT_LT( fine.slip, 1e-12 );
    EXPECT_GT( spinRigidPair( axis, 2, 2000, false ).max_err_s, 0.5 );
}

TEST( Contact, APackedClusterRotatedAsAWholeEvolvesAsTheRotatedCluster )
{
    // Rotation invariance of the whole contact law with history: the packed cluster, its state
    // turned by an arbitrary R, stepped 1000 steps, equals R applied to the unturned run (to
    // round-off: the cell list visits pairs in another order, so sums differ in the last bits).
    const HostState h = packedCluster();
    const Index n = h.numOwned();
    const Vec3 axis = ( 1.0 / std::sqrt( 0.09 + 0.64 + 0.25 ) ) * Vec3( 0.3, -0.8, 0.5 );
    const double angle = 1.1;
    HostState turned( n );
    Kokkos::deep_copy( turned.radius, h.radius );
    Kokkos::deep_copy( turned.mass, h.mass );
    Kokkos::deep_copy( turned.inertia, h.inertia );
    Kokkos::deep_copy( turned.id, h.id );
    for ( Index i = 0; i < n; ++i )
    {
        store3( turned.x, i, rigidlyRotated( load3( h.x, i ), axis, angle ) );
        store3( turned.v, i, rigidlyRotated( load3( h.v, i ), axis, angle ) );
        store3( turned.omega, i, rigidlyRotated( load3( h.omega, i ), axis, angle ) );
    }
    ContactParams params;
    params.material.k_n = 1e6;
    ContactRig a( h, params ), b( turned, params );
    const double dt = contactDuration( 1e6, 0.5 * 2000.0 * 4.18879 * 0.059, 0.55 ) / 50.0;
    std::size_t contacts = 0;
    for ( int s = 0; s < 1000; ++s )
    {
        a.step( dt );
        b.step( dt );
        contacts = std::max( contacts, a.solver.stats().pair_contacts );
    }
    EXPECT_GT( contacts, 100u );
    const HostState ea = a.host(), eb = b.host();
    double dx = 0, dv = 0, dw = 0, v_scale = 0, w_scale = 0;
    for ( Index i = 0; i < n; ++i )
    {
        dx = std::max( dx, norm( rigidlyRotated( load3( ea.x, i ), axis, angle ) - load3( eb.x, i ) ) );
        dv = std::max( dv, norm( rigidlyRotated( load3( ea.v, i ), axis, angle ) - load3( eb.v, i ) ) );
        dw = std::max( dw, norm( rigidlyRotated( load3( ea.omega, i ), axis, angle ) - load3( eb.omega, i ) ) );
        v_scale = std::max( v_scale, norm( load3( ea.v, i ) ) );
        w_scale = std::max( w_scale, norm( load3( ea.omega, i ) ) );
    }
    EXPECT_LT( dx, 1e-10 ); // metres, in a 5 m cluster
    EXPECT_LT( dv, 1e-8 * v_scale );
    EXPECT_LT( dw, 1e-8 * w_scale );
}
