// The contact law against physical laws: restitution and duration of a binary collision, a sliding
// sphere's deceleration and its 5/7 rolling speed, rolling and twisting resistance, static friction
// on an incline, energy without dissipation, momentum with the full model. (Frame indifference of
// the springs: test_contact_frame.cpp.)
#include "ContactRig.hpp"

#include "contact/StiffnessAdvisor.hpp"
#include "core/Random.hpp"
#include "core/Units.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace rubble;
using namespace rubble::test;

namespace
{
ContactMaterial frictionless( double k_n, double eps )
{
    ContactMaterial m;
    m.k_n = k_n;
    m.eps_n = m.eps_t = eps;
    m.mu_s = m.mu_t = m.mu_r = 0.0;
    return m;
}
} // namespace

class BinaryCollision : public ::testing::TestWithParam<double>
{
};

TEST_P( BinaryCollision, RestitutionAndDurationMatchTheLinearSpring )
{
    const double eps = GetParam(), k = 1e6, m = 2.0, r = 0.5, v0 = 0.2;
    HostState h = spheres( 2, r, m );
    h.x( 0, 0 ) = -r - 1e-3;
    h.x( 1, 0 ) = r + 1e-3;
    h.v( 0, 0 ) = v0;
    h.v( 1, 0 ) = -v0;
    ContactParams params;
    params.material = frictionless( k, eps );
    params.material.mu_s = 1.0; // head-on: friction must not matter
    ContactRig rig( h, params );
    const double mu = 0.5 * m;
    const double t_c = contactDuration( k, mu, eps );
    // 2000 steps per contact: contact start/end are resolved to dt/t_c = 5e-4, far inside the 1% bound.
    const double dt = t_c / 2000.0;
    int in_contact = 0;
    double t_first = -1, t_last = -1;
    for ( int s = 0; s < 6000; ++s )
    {
        rig.step( dt );
        if ( rig.solver.stats().pair_contacts > 0 )
        {
            ++in_contact;
            if ( t_first < 0 )
                t_first = rig.t;
            t_last = rig.t;
        }
    }
    const HostState out = rig.host();
    const double e_measured = ( out.v( 1, 0 ) - out.v( 0, 0 ) ) / ( 2 * v0 );
    EXPECT_NEAR( e_measured, eps, 0.01 * eps ) << "eps_n = " << eps;
    // Duration: pi / omega_d with omega_d^2 = (k/mu) pi^2 / (pi^2 + ln^2 eps); measured to +-dt.
    EXPECT_NEAR( t_last - t_first + dt, t_c, 0.01 * t_c );
    EXPECT_EQ( out.v( 0, 1 ), 0.0 );
    EXPECT_EQ( out.omega( 0, 2 ), 0.0 );
}
INSTANTIATE_TEST_SUITE_P( Contact, BinaryCollision, ::testing::Values( 0.3, 0.55, 0.9 ) );

namespace
{
// A sphere resting on the plane z = 0 (at its equilibrium overlap), under g.
struct SphereOnPlane
{
    double r = 0.1, m = 1.0, k = 2e6, g = 9.81;
    HostState h;
    ContactParams params;
    SphereOnPlane( const ContactMaterial& mat, const Vec3& normal = Vec3( 0, 0, 1 ) )
    {
        h = spheres( 1, r, m );
        const Vec3 n = ( 1.0 / norm( normal ) ) * normal;
        const double depth = r - m * g * n.z / k; // centre height above the plane
        for ( int d = 0; d < 3; ++d )
            h.x( 0, d ) = depth * n[d];
        params.material = mat;
        params.material.k_n = k;
        params.walls = { Wall::plane( Vec3(), n ) };
    }
    double contactTime() const { return contactDuration( k, m, params.material.eps_n ); }
};
} // namespace

TEST( Contact, SlidingSphereDeceleratesAtMuGThenRollsAtFiveSevenths )
{
    ContactMaterial mat;
    mat.mu_s = 0.4;
    mat.mu_r = 0.0; // rolling resistance off
    mat.mu_t = 0.0;
    SphereOnPlane s( mat );
    const double v0 = 1.0;
    s.h.v( 0, 0 ) = v0;
    ContactRig rig( s.h, s.params, Vec3( 0, 0, -s.g ) );
    const double dt = s.contactTime() / 50.0;
    // Sliding phase ends when v = r omega, after t_s = (2/7) v0 / (mu g).
    const double t_s = 2.0 / 7.0 * v0 / ( mat.mu_s * s.g );
    const int n_half = static_cast<int>( 0.5 * t_s / dt );
    for ( int k = 0; k < n_half; ++k )
        rig.step( dt );
    const double v_half = rig.host().v( 0, 0 );
    // Deceleration mu g during sliding (2%: the first steps settle the normal spring).
    EXPECT_NEAR( ( v0 - v_half ) / rig.t, mat.mu_s * s.g, 0.02 * mat.mu_s * s.g );
    while ( rig.t < 3 * t_s )
        rig.step( dt );
    const HostState out = rig.host();
    EXPECT_NEAR( out.v( 0, 0 ), 5.0 / 7.0 * v0, 0.01 * 5.0 / 7.0 * v0 );
    EXPECT_NEAR( out.omega( 0, 1 ) * s.r, out.v( 0, 0 ), 0.01 * out.v( 0, 0 ) ); // rolls without slipping
}

TEST( Contact, RollingResistanceStopsARollingSphere )
{
    ContactMaterial mat;
    mat.mu_s = 0.4;
    mat.mu_r = 0.3;
    SphereOnPlane s( mat );
    const double v0 = 0.5;
    s.h.v( 0, 0 ) = v0;
    s.h.omega( 0, 1 ) = v0 / s.r; // rolling from the start
    ContactRig rig( s.h, s.params, Vec3( 0, 0, -s.g ) );
    const double dt = s.contactTime() / 50.0;
    // The rolling torque is at most M_R,max = mu_R beta R m g: it stops the sphere no sooner than
    // t_min = (7/5) m v0 r / M_R,max... with R = r for a wall: decelerates at <= (5/7) mu_R beta g.
    const double a_max = 5.0 / 7.0 * mat.mu_r * mat.beta * s.g;
    double t_stop = -1;
    while ( rig.t < 3 * v0 / a_max )
    {
        rig.step( dt );
        if ( t_stop < 0 && std::abs( rig.host().v( 0, 0 ) ) < 1e-3 * v0 )
            t_stop = rig.t;
    }
    EXPECT_LT( std::abs( rig.host().v( 0, 0 ) ), 1e-3 * v0 );
    // The capped torque decelerates the rolling sphere at (5/7) mu_R beta g on average (the
    // tangential spring rings around that): it stops at v0 / a_max, within 5%.
    EXPECT_NEAR( t_stop, v0 / a_max, 0.05 * v0 / a_max );
}

TEST( Contact, RollingTorqueNeverExceedsItsCap )
{
    // The model alone, for a sphere rolling on a wall (u_t = 0, spin about the tangent): then
    // F_S = 0 and M_T = 0, so the torque on i is M_R, which must never exceed mu_R beta R |F_N|.
    ContactMaterial mat;
    mat.k_n = 2e6;
    const SpringDashpotSlider model( mat );
    ContactHistory h;
    const double r = 0.1, m = 1.0, x = 5e-6, dt = 4e-5;
    double max_ratio = 0;
    for ( int k = 0; k < 4000; ++k )
    {
        const double w = 10.0 * std::sin( 0.003 * k ); // spin reverses: stick, slip, back
        const Vec3 wi( 0, w, 0 ), n( 0, 0, -1 );
        ContactPoint c = wallContact( n, r - x, r, m, Vec3(), wi, Vec3() );
        c.v_c = Vec3(); // pure rolling: no slip at the contact point
        const ContactResult out = model.evaluate( c, dt, h );
        const double m_r_max = mat.mu_r * mat.beta * r * mat.k_n * x;
        max_ratio = std::max( max_ratio, norm( out.torque_i ) / m_r_max );
        EXPECT_EQ( out.force_i.x, 0.0 );
    }
    EXPECT_LE( max_ratio, 1.0 + 1e-12 );
    EXPECT_GT( max_ratio, 0.99 ); // the cap is reached (the test would pass vacuously otherwise)
}

TEST( Contact, TwistingTorqueIsCappedAndStopsASpinningSphere )
{
    ContactMaterial mat;
    mat.mu_s = 0.5;
    SphereOnPlane s( mat );
    const double w0 = 5.0;
    s.h.omega( 0, 2 ) = w0;
    ContactRig rig( s.h, s.params, Vec3( 0, 0, -s.g ) );
    const double dt = s.contactTime() / 50.0;
    // While slipping: I dw/dt = -M_T,max = -mu_T beta r mu_S m g.
    const double alpha = mat.mu_t * mat.beta * s.r * mat.mu_s * s.m * s.g / ( 0.4 * s.m * s.r * s.r );
    const double t_stop = w0 / alpha;
    while ( rig.t < 0.5 * t_stop )
        rig.step( dt );
    EXPECT_NEAR( ( w0 - rig.host().omega( 0, 2 ) ) / rig.t, alpha, 0.02 * alpha );
    while ( rig.t < 2.0 * t_stop )
        rig.step( dt );
    EXPECT_LT( std::abs( rig.host().omega( 0, 2 ) ), 1e-3 * w0 );
}

TEST( Contact, SphereRestsBelowItsFrictionAngleAndMovesAbove )
{
    // A sphere on an incline stays put while the rolling torque cap holds it, tan a < mu_R beta,
    // and sliding friction holds it, tan a < mu_S (here mu_R beta = 0.525, mu_S = 1).
    ContactMaterial mat; // nominal: mu_S = 1, beta = 0.5, mu_R = 1.05
    for ( double deg : { 20.0, 35.0 } )
    {
        const double a = deg * units::pi / 180.0;
        SphereOnPlane s( mat, Vec3( -std::sin( a ), 0, std::cos( a ) ) );
        ContactRig rig( s.h, s.params, Vec3( 0, 0, -s.g ) );
        const double dt = s.contactTime() / 50.0;
        const double x0 = s.h.x( 0, 0 );
        while ( rig.t < 0.5 )
            rig.step( dt );
        const double moved = std::abs( rig.host().x( 0, 0 ) - x0 );
        if ( deg < 27 )
            // Held by springs: only the elastic set-up displacement, microns (mg sin a / k_S ~ 1e-5 m).
            EXPECT_LT( moved, 1e-4 ) << deg << " deg";
        else
            // Free rolling would cover (5/14) g sin a t^2 = 0.5 m; the capped resistance leaves most of it.
            EXPECT_GT( moved, 0.05 ) << deg << " deg";
    }
}

TEST( Contact, EnergyIsConservedWithoutDissipation )
{
    // ~1000 spheres in a closed box of six walls, elastic and frictionless: E = KE + sum 1/2 k x^2.
    const int side = 10;
    const double r = 0.5, m = 1.0, k = 1e4;
    HostState h = spheres( side * side * side, r, m );
    Random rng( 11 );
    for ( int i = 0; i < side * side * side; ++i )
    {
        h.x( i, 0 ) = ( i % side + 0.5 ) * 1.05;
        h.x( i, 1 ) = ( ( i / side ) % side + 0.5 ) * 1.05;
        h.x( i, 2 ) = ( i / ( side * side ) + 0.5 ) * 1.05;
        for ( int d = 0; d < 3; ++d )
            h.v( i, d ) = rng.uniform( -0.5, 0.5 );
    }
    const double box = side * 1.05;
    ContactParams params;
    params.material = frictionless( k, 1.0 );
    for ( int d = 0; d < 3; ++d )
    {
        Vec3 n;
        n[d] = 1.0;
        params.walls.push_back( Wall::plane( Vec3(), n ) );
        Vec3 p;
        p[d] = box;
        params.walls.push_back( Wall::plane( p, -n ) );
    }
    ContactRig rig( h, params );
    auto energy = [&]()
    {
        const HostState s = rig.host();
        double e = computeMoments( ExecSpace(), rig.p ).kineticEnergy();
        for ( Index i = 0; i < s.numOwned(); ++i )
        {
            for ( Index j = i + 1; j < s.numOwned(); ++j )
            {
                const double d = norm( load3( s.x, i ) - load3( s.x, j ) );
                if ( d < 2 * r )
                    e += 0.5 * k * ( 2 * r - d ) * ( 2 * r - d );
            }
            for ( int d = 0; d < 3; ++d )
            {
                const double lo = r - s.x( i, d ), hi = s.x( i, d ) + r - box;
                e += lo > 0 ? 0.5 * k * lo * lo : 0.0;
                e += hi > 0 ? 0.5 * k * hi * hi : 0.0;
            }
        }
        return e;
    };
    const double e0 = energy();
    const double dt = contactDuration( k, 0.5 * m, 1.0 ) / 100.0;
    const int steps = 100000;
    for ( int s = 0; s < steps; ++s )
        rig.step( dt );
    const double e1 = energy();
    // Leapfrog on piecewise-linear springs: each contact onset/release (a kink in the force) leaves
    // an O((omega dt)^2) energy error of random sign; with 100 steps per contact the sum over the
    // run's ~1e5 collisions stays below the 1e-4 (measured 4e-5; 50 steps gave 1.4e-4).
    EXPECT_LT( std::abs( e1 - e0 ) / e0, 1e-4 ) << "e0 = " << e0 << ", e1 = " << e1;
    EXPECT_GT( rig.solver.stats().builds, 1u );
}

TEST( Contact, MomentumAndAngularMomentumAreConservedWithTheFullModel )
{
    // The packed cluster, full model on.
    const HostState h = packedCluster();
    const Index n = h.numOwned();
    ContactParams params;
    params.material.k_n = 1e6;
    ContactRig rig( h, params );
    const Moments m0 = computeMoments( ExecSpace(), rig.p );
    double p_scale = 0, l_scale = 0;
    for ( Index i = 0; i < n; ++i )
    {
        p_scale += h.mass( i ) * norm( load3( h.v, i ) );
        l_scale += h.inertia( i ) * norm( load3( h.omega, i ) ) + h.mass( i ) * norm( load3( h.v, i ) ) * 5.0;
    }
    const double dt = contactDuration( 1e6, 0.5 * 2000.0 * 4.18879 * 0.059, 0.55 ) / 50.0;
    std::size_t max_contacts = 0;
    for ( int s = 0; s < 2000; ++s )
    {
        rig.step( dt );
        max_contacts = std::max( max_contacts, rig.solver.stats().pair_contacts );
    }
    const Moments m1 = computeMoments( ExecSpace(), rig.p );
    EXPECT_GT( max_contacts, 100u );
    // Pair forces are equal and opposite and act at one shared point, the twisting/rolling
    // couples cancel: both momenta are conserved to round-off (1e-12 of their scales).
    EXPECT_LT( norm( m1.momentum() - m0.momentum() ), 1e-12 * p_scale );
    EXPECT_LT( norm( m1.angularMomentum() - m0.angularMomentum() ), 1e-12 * l_scale );
}

TEST( Contact, ProposedStiffnessKeepsAnImpactBelowTheTargetOverlap )
{
    // The advisor's impact criterion, checked by the law it is derived from: a head-on collision
    // at the design speed between the lightest spheres peaks below 1% of r_min (damping only
    // lowers the peak), and the proposed dt resolves the collision with 40 steps.
    const double r = 10.0, m = 1.2e7, v = 0.4;
    StiffnessInput in;
    in.r_min = in.r_max = r;
    in.mu_min = 0.5 * m;
    in.body_mass = 5.23e11;
    in.body_radius = 390.0;
    in.impact_speed = v;
    const StiffnessProposal p = proposeStiffness( in );
    EXPECT_GT( p.impact_k, p.static_k );
    EXPECT_NE( p.reason.find( "impact" ), std::string::npos );
    HostState h = spheres( 2, r, m );
    h.x( 0, 0 ) = -r - 0.01;
    h.x( 1, 0 ) = r + 0.01;
    h.v( 0, 0 ) = 0.5 * v;
    h.v( 1, 0 ) = -0.5 * v;
    ContactParams params;
    params.material = frictionless( p.k_n, 0.55 );
    ContactRig rig( h, params );
    double peak = 0;
    for ( int k = 0; k < 400; ++k )
    {
        rig.step( p.dt );
        peak = std::max( peak, rig.solver.stats().max_overlap );
    }
    EXPECT_LE( peak, 0.01 * r );
    EXPECT_GT( peak, 0.005 * r ); // and not needlessly stiff
    // Static criterion: the central pressure of a uniform sphere, (2 pi / 3) G rho^2 R^2.
    const double rho = in.body_mass / ( 4.0 / 3.0 * units::pi * std::pow( in.body_radius, 3 ) );
    EXPECT_NEAR( p.central_pressure, 2.0 * units::pi / 3.0 * units::G * rho * rho * 390.0 * 390.0, 1e-9 );
}

TEST( Contact, SphereRestsInAShellAndRidesTheShaker )
{
    // A sphere at the bottom of a shell under g sits at the overlap m g / k; when the shell
    // oscillates gently (peak acceleration A (2 pi f)^2 = 0.4 g < g) the sphere rides along.
    const double r = 0.1, m = 1.0, k = 2e6, g = 9.81, big_r = 1.0;
    const double amp = 0.01, freq = std::sqrt( 0.4 * g / amp ) / ( 2 * units::pi );
    for ( double a : { 0.0, amp } )
    {
        HostState h = spheres( 1, r, m );
        h.x( 0, 2 ) = -( big_r - r ) - m * g / k;                 // pressed into the bottom by m g / k
        h.v( 0, 2 ) = a * 2 * units::pi * ( a > 0 ? freq : 0.0 ); // moving with the wall at t = 0
        ContactParams params;
        params.material.k_n = k;
        params.walls = { Wall::shell( Vec3(), big_r, a, a > 0 ? freq : 0.0 ) };
        ContactRig rig( h, params, Vec3( 0, 0, -g ) );
        const double dt = contactDuration( k, m, 0.55 ) / 50.0;
        double worst = 0;
        while ( rig.t < 3.0 / ( a > 0 ? freq : 10.0 ) )
        {
            rig.step( dt );
            const double expected = -( big_r - r ) - m * g / k + params.walls[0].offset( rig.t ).z;
            worst = std::max( worst, std::abs( rig.host().x( 0, 2 ) - expected ) );
        }
        // Static: exact to the spring's ringing (< overlap). Shaking: the spring's extra load
        // m A (2 pi f)^2 / k = 2e-6 m plus ringing: 2e-5 m, against an amplitude of 1e-2 m.
        EXPECT_LT( worst, a > 0 ? 2e-5 : 5e-6 ) << "amplitude " << a;
        EXPECT_EQ( rig.solver.stats().wall_contacts, 1u );
    }
}

TEST( Contact, SmallPileRestsBelowItsFrictionAngleAndSlidesAbove )
{
    // A tetrahedral pile (three spheres touching on the plane, one on top) on an incline. Below
    // the friction angle the springs hold it (it moves microns); above tan a > mu_S it slides off.
    ContactMaterial mat;
    mat.mu_s = 0.5; // sliding angle 26.6 deg; the rolling cap (mu_R beta = 0.525) is not the limit for a pile
    const double r = 0.1, m = 1.0, k = 2e6, g = 9.81;
    for ( double deg : { 15.0, 40.0 } )
    {
        const double a = deg * units::pi / 180.0;
        const Vec3 n( -std::sin( a ), 0, std::cos( a ) ), t1( std::cos( a ), 0, std::sin( a ) ), t2( 0, 1, 0 );
        HostState h = spheres( 4, r, m );
        const double base = r - 1.5 * m * g * std::cos( a ) / k; // roughly pre-loaded
        for ( int i = 0; i < 3; ++i )
        {
            const double phi = 2 * units::pi * i / 3;
            const Vec3 x = ( 2 * r / std::sqrt( 3.0 ) * std::cos( phi ) ) * t1 +
                           ( 2 * r / std::sqrt( 3.0 ) * std::sin( phi ) ) * t2 + base * n;
            store3( h.x, i, x );
        }
        store3( h.x, 3, ( base + 2 * r * std::sqrt( 2.0 / 3.0 ) ) * n );
        ContactParams params;
        params.material = mat;
        params.material.k_n = k;
        params.walls = { Wall::plane( Vec3(), n ) };
        ContactRig rig( h, params, Vec3( 0, 0, -g ) );
        const double dt = contactDuration( k, 0.5 * m, mat.eps_n ) / 50.0;
        const HostState start = rig.host();
        while ( rig.t < 0.5 )
            rig.step( dt );
        const HostState end = rig.host();
        double moved = 0;
        for ( Index i = 0; i < 4; ++i )
            moved = std::max( moved, norm( load3( end.x, i ) - load3( start.x, i ) ) );
        if ( deg < 26 )
            EXPECT_LT( moved, 2e-4 ) << deg << " deg"; // settling of the springs only
        else
            EXPECT_GT( moved, 0.05 ) << deg << " deg"; // (g sin a - mu g cos a) t^2 / 2 = 0.3 m
        if ( deg < 26 )
        {
            EXPECT_GE( rig.solver.stats().pair_contacts, 2u ); // the top sphere rests in the downhill groove
        }
    }
}
