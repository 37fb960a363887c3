// Study analysis on synthetic data: the T_c1/T_c2 detectors, the creep test, the kappa fit, and the
// Drucker-Prager upper spin limit against an independent numerical solution.
#include "TestHelpers.hpp"

#include "analysis/ContinuumTheory.hpp"
#include "analysis/CriticalLimits.hpp"
#include "core/Hdf5File.hpp"
#include "core/Random.hpp"
#include "core/Units.hpp"
#include "core/app/run/SpinLimits.hpp"
#include "core/app/study/Tc3Search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

using namespace rubble;

namespace
{
double gauss( Random& r )
{
    return std::sqrt( -2.0 * std::log( 1.0 - r.uniform() ) ) * std::cos( 2.0 * units::pi * r.uniform() );
}

// Bisection on [lo, hi] for the point where f turns positive (f(lo) <= 0 < f(hi)): the oracle of
// the closed forms below.
template <class F>
double firstPositive( F f, double lo, double hi )
{
    for ( int it = 0; it < 200; ++it )
    {
        const double mid = 0.5 * ( lo + hi );
        ( f( mid ) > 0 ? hi : lo ) = mid;
    }
    return lo;
}

struct Hold
{
    std::vector<double> t, theta, eta, cn;
};

// A hold of 20,000 s sampled every 50 s: theta_max oscillating by +-4 deg (period 600 s) with
// noise, eta_B and CN noisy; trends added by the caller.
Hold hold( std::uint64_t seed, double theta_trend, double eta_trend, double cn_trend, double eta_step = 0.0 )
{
    Random r( seed );
    Hold h;
    for ( double t = 0; t <= 20000; t += 50 )
    {
        const double f = t / 20000.0;
        h.t.push_back( t );
        h.theta.push_back( 40 + 4 * std::sin( 2 * units::pi * t / 600 ) + 1.0 * gauss( r ) + theta_trend * f );
        h.eta.push_back( 0.64 + 1e-4 * gauss( r ) + eta_trend * f + ( t > 14000 ? eta_step : 0.0 ) );
        h.cn.push_back( 5.5 + 0.02 * gauss( r ) + cn_trend * f );
    }
    return h;
}
} // namespace

TEST( SpinLimits, DetectorsFindTheCrossingRow )
{
    std::vector<double> t, T, ba, ca, eta;
    Random r( 3 );
    for ( int k = 0; k <= 200; ++k )
    {
        t.push_back( 100.0 * k );
        T.push_back( 5.0 - 0.01 * k );
        ba.push_back( 0.95 + 0.002 * gauss( r ) );                      // noise below the tolerance
        ca.push_back( 0.90 - ( k >= 120 ? 0.02 : 0.0 ) );               // a step at row 120
        eta.push_back( 0.64 - ( k > 50 ? 2.1e-5 * ( k - 50 ) : 0.0 ) ); // dilation from row 50
    }
    const SpinLimits l = findSpinLimits( t, T, ba, ca, eta, 1000.0 );
    ASSERT_TRUE( l.c1.reached );
    EXPECT_EQ( l.c1.quantity, "c_over_a" );
    EXPECT_DOUBLE_EQ( l.c1.time_s, 12000.0 );
    EXPECT_NEAR( l.c1.period_h, 5.0 - 1.2, 1e-12 );
    ASSERT_TRUE( l.c2.reached );
    // |d eta| = 2.1e-5 (k - 50) > 1e-3 first at k = 98 (1.008e-3; at k = 97, 9.87e-4).
    EXPECT_DOUBLE_EQ( l.c2.time_s, 9800.0 );
    std::vector<double> flat( t.size(), 0.9 );
    const SpinLimits none = findSpinLimits( t, T, flat, flat, std::vector<double>( t.size(), 0.64 ), 0.0 );
    EXPECT_FALSE( none.c1.reached );
    EXPECT_FALSE( none.c2.reached );
}

TEST( CreepTest, StableHoldsAreStableAndCreepIsCaught )
{
    // No trend (20 noise realisations, theta_max oscillating): never "creeping".
    for ( std::uint64_t seed = 1; seed <= 20; ++seed )
    {
        const Hold h = hold( seed, 0, 0, 0 );
        const CreepVerdict v = creepTest( h.t, h.theta, h.eta, h.cn );
        EXPECT_FALSE( v.creeping ) << "seed " << seed << ": " << v.reason;
    }
    // Shear stress still rising: +3 deg over the hold.
    const Hold up = hold( 7, 3.0, 0, 0 );
    CreepVerdict v = creepTest( up.t, up.theta, up.eta, up.cn );
    EXPECT_TRUE( v.creeping );
    EXPECT_NE( v.reason.find( "theta_max" ), std::string::npos ) << v.reason;
    // Dilation: eta_B falling by 1e-3; contacts lost: CN falling by 0.2.
    const Hold dil = hold( 8, 0, -1e-3, 0 );
    v = creepTest( dil.t, dil.theta, dil.eta, dil.cn );
    EXPECT_TRUE( v.creeping );
    EXPECT_NE( v.reason.find( "eta_B" ), std::string::npos ) << v.reason;
    const Hold loss = hold( 9, 0, 0, -0.2 );
    EXPECT_TRUE( creepTest( loss.t, loss.theta, loss.eta, loss.cn ).creeping );
    // Compaction (eta_B rising) is not a failure direction.
    const Hold comp = hold( 10, 0, +1e-3, 0 );
    EXPECT_FALSE( creepTest( comp.t, comp.theta, comp.eta, comp.cn ).creeping );
    // A step (a late rearrangement, -5e-4 in eta_B at 70% of the hold) counts as creep.
    const Hold step = hold( 11, 0, 0, 0, -5e-4 );
    EXPECT_TRUE( creepTest( step.t, step.theta, step.eta, step.cn ).creeping );
    // A trend below the floor (0.2 deg) is not creep, however clean.
    const Hold tiny = hold( 12, 0.2, 0, 0 );
    EXPECT_FALSE( creepTest( tiny.t, tiny.theta, tiny.eta, tiny.cn ).creeping );
}

// Contacts open in batches: a 2000-sphere pile's coordination number moves by ~0.001 between
// outputs and, when one grain settles into a new seat, by 0.02-0.05 at once (docs/studies.md, "A
// creep must be confirmed"). These holds have that noise; `steps` lists (time, fall).
Hold contactHold( std::uint64_t seed, double cn_trend, const std::vector<std::pair<double, double>>& steps )
{
    Hold h = hold( seed, 0, 0, 0 );
    Random r( seed + 1000 );
    for ( std::size_t k = 0; k < h.t.size(); ++k )
    {
        double cn = 4.0 + 0.003 * gauss( r ) + cn_trend * h.t[k] / 20000.0;
        for ( const auto& s : steps )
            if ( h.t[k] > s.first )
                cn += s.second;
        h.cn[k] = cn;
    }
    return h;
}

TEST( CreepTest, OneRearrangementIsNotCreep )
{
    CreepTestOptions counting_it;
    counting_it.coordination_events = false;
    // One fall of 0.04 (twice the floor) at several places in the middle of the analysed two thirds
    // of the hold (a step near either end of it is no significant trend even without the rule):
    // a significant trend by itself, but carried by one event.
    for ( double at : { 11000.0, 12000.0, 13350.0, 15500.0 } )
    {
        const Hold h = contactHold( 21, 0, { { at, -0.04 } } );
        const CreepVerdict old = creepTest( h.t, h.theta, h.eta, h.cn, counting_it );
        EXPECT_TRUE( old.creeping ) << "step at " << at << " s: " << old.reason; // what the test guards against
        const CreepVerdict v = creepTest( h.t, h.theta, h.eta, h.cn );
        EXPECT_FALSE( v.creeping ) << "step at " << at << " s: " << v.reason;
        EXPECT_TRUE( v.coordination_one_event );
        EXPECT_NEAR( v.coordination_event.step, -0.04, 0.004 ) << at;
        EXPECT_NEAR( v.coordination_event.at_s, at, 60.0 ) << at;
        EXPECT_NE( v.reason.find( "one rearrangement" ), std::string::npos ) << v.reason;
    }
}

TEST( CreepTest, GradualOrRepeatedContactLossIsCreep )
{
    // A steady loss of 0.08 over the hold (0.053 over the analysed part) under the noisier CN of
    // hold() (0.02 a sample): every realisation creeps, as without the event rule.
    for ( std::uint64_t seed = 31; seed <= 40; ++seed )
    {
        const Hold h = hold( seed, 0, 0, -0.08 );
        const CreepVerdict v = creepTest( h.t, h.theta, h.eta, h.cn );
        EXPECT_TRUE( v.creeping ) << "seed " << seed << ": " << v.reason;
        EXPECT_FALSE( v.coordination_one_event ) << seed;
    }
    // Two rearrangements in the analysed part: the loss goes on.
    const Hold two = contactHold( 22, 0, { { 11000.0, -0.04 }, { 15500.0, -0.04 } } );
    CreepVerdict v = creepTest( two.t, two.theta, two.eta, two.cn );
    EXPECT_TRUE( v.creeping ) << v.reason;
    // A creep with a collapse in it (the largest event is most of the fall, but the loss beside it
    // is a trend of its own).
    const Hold collapse = contactHold( 23, -0.1, { { 14000.0, -0.15 } } );
    v = creepTest( collapse.t, collapse.theta, collapse.eta, collapse.cn );
    EXPECT_TRUE( v.creeping ) << v.reason;
    EXPECT_NEAR( v.coordination_event.step, -0.15, 0.02 );
}

TEST( CreepTest, WithEtaEventsOneStepOfEtaBIsNotCreep )
{
    // CreepTestOptions::eta_events (off in the studies): the step that counts as creep by default
    // (-5e-4 in eta_B at 70% of the hold) is one event; a steady dilation and two steps still creep.
    CreepTestOptions events;
    events.eta_events = true;
    const Hold step = hold( 11, 0, 0, 0, -5e-4 );
    const CreepVerdict by_default = creepTest( step.t, step.theta, step.eta, step.cn );
    EXPECT_TRUE( by_default.creeping ) << by_default.reason;
    const CreepVerdict v = creepTest( step.t, step.theta, step.eta, step.cn, events );
    EXPECT_FALSE( v.creeping ) << v.reason;
    EXPECT_TRUE( v.eta_one_event );
    EXPECT_NEAR( v.eta_event.step, -5e-4, 1e-4 );
    EXPECT_NE( v.reason.find( "one event" ), std::string::npos ) << v.reason;
    for ( std::uint64_t seed = 41; seed <= 46; ++seed )
    {
        const Hold dil = hold( seed, 0, -1e-3, 0 );
        const CreepVerdict d = creepTest( dil.t, dil.theta, dil.eta, dil.cn, events );
        EXPECT_TRUE( d.creeping ) << "seed " << seed << ": " << d.reason;
        EXPECT_FALSE( d.eta_one_event ) << seed;
    }
    Hold two = hold( 47, 0, 0, 0 );
    for ( std::size_t k = 0; k < two.t.size(); ++k )
        two.eta[k] += ( two.t[k] > 11000 ? -4e-4 : 0.0 ) + ( two.t[k] > 15500 ? -4e-4 : 0.0 );
    const CreepVerdict t2 = creepTest( two.t, two.theta, two.eta, two.cn, events );
    EXPECT_TRUE( t2.creeping ) << t2.reason;
}

TEST( CreepTest, AHoldsFileIsJudgedWithTheOptionsGiven )
{
    // holdCreepTest reads the hold's rows from a diagnostics file (from hold_from_s on) and judges them
    // with the options it is given: the one eta_B step above creeps by default, not with eta_events
    // (the study key creep_eta_events passes them).
    const Hold step = hold( 11, 0, 0, 0, -5e-4 );
    const double hold_from = 5000.0;
    std::vector<double> t, T, disrupted, far;
    std::vector<double> th( 10, 40.0 ), eta( 10, 0.66 ), cn( 10, 5.0 ); // rows before the hold: not read
    for ( int k = 0; k < 10; ++k )
        t.push_back( 500.0 * k );
    for ( std::size_t k = 0; k < step.t.size(); ++k )
    {
        t.push_back( hold_from + step.t[k] );
        th.push_back( step.theta[k] );
        eta.push_back( step.eta[k] );
        cn.push_back( step.cn[k] );
    }
    T.assign( t.size(), 2.4 );
    disrupted.assign( t.size(), 0.0 );
    for ( double tk : t ) // a sphere leaving the surface 12,000 s into the hold (and one far out before it)
        far.push_back( tk < hold_from ? 900.0 : tk < hold_from + 12000 ? 400.0 : 450.0 );
    const std::string file = test::freshDir( "creep_file" ) + "/diagnostics.h5";
    {
        Hdf5File f( file, Hdf5File::Mode::WriteAtomic );
        f.createGroup( "/diagnostics" );
        const std::vector<std::uint64_t> n{ t.size() };
        f.writeDataset( "/diagnostics/time_s", t, n );
        f.writeDataset( "/diagnostics/theta_max_deg", th, n );
        f.writeDataset( "/diagnostics/eta_b", eta, n );
        f.writeDataset( "/diagnostics/coordination_number", cn, n );
        f.writeDataset( "/diagnostics/spin_period_target_h", T, n );
        f.writeDataset( "/diagnostics/disrupted", disrupted, n );
        f.writeDataset( "/diagnostics/max_distance_m", far, n );
        f.commit();
    }
    const HoldCreep by_default = holdCreepTest( file, hold_from );
    EXPECT_DOUBLE_EQ( by_default.lift_off_s, 12000.0 );
    EXPECT_TRUE( by_default.verdict.creeping ) << by_default.verdict.reason;
    EXPECT_DOUBLE_EQ( by_default.duration_s, 20000.0 );
    EXPECT_DOUBLE_EQ( by_default.period_h, 2.4 );
    CreepTestOptions events;
    events.eta_events = true;
    const HoldCreep with_events = holdCreepTest( file, hold_from, events );
    EXPECT_FALSE( with_events.verdict.creeping ) << with_events.verdict.reason;
    EXPECT_TRUE( with_events.verdict.eta_one_event );
    // The study's verdict (Tc3Search): stable with eta_events; creeping by the lift-off with creep_lift_off.
    EXPECT_FALSE( holdVerdict( file, hold_from, true ).creeping );
    EXPECT_DOUBLE_EQ( holdVerdict( file, hold_from, true ).lift_off_s, 12000.0 );
    const HoldResult lifted = holdVerdict( file, hold_from, true, true );
    EXPECT_TRUE( lifted.creeping );
    EXPECT_FALSE( lifted.disrupted );
    EXPECT_NE( lifted.reason.find( "lifted off the surface at 12000 s" ), std::string::npos ) << lifted.reason;
    // A reason of the creep test itself is kept: the default verdict creeps by eta_B already.
    EXPECT_EQ( holdVerdict( file, hold_from, false, true ).reason, by_default.verdict.reason );
}

TEST( KappaFit, RecoversKappaAndTheCriticalDensity )
{
    const double kappa = 0.78;
    std::vector<double> rho, omega;
    Random r( 4 );
    for ( double d : { 1800.0, 2100.0, 2400.0, 2730.0, 3000.0 } )
    {
        rho.push_back( d );
        omega.push_back( kappa * std::sqrt( 4 * units::pi * units::G * d / 3 ) * ( 1 + 0.005 * gauss( r ) ) );
    }
    const KappaFit f = fitKappa( rho, omega, 2.26 );
    EXPECT_NEAR( f.kappa / kappa, 1.0, 0.01 );
    EXPECT_GT( f.stderr_kappa, 0.0 );
    // Independently: bisection for the density at which the fitted law gives a 2.26 h period.
    const double rho_c = firstPositive(
        [&]( double d )
        { return 2.26 - 2 * units::pi / ( f.kappa * std::sqrt( 4 * units::pi * units::G * d / 3 ) ) / 3600; },
        100, 1e5 );
    EXPECT_NEAR( f.critical_density / rho_c, 1.0, 1e-9 );
}

TEST( ContinuumTheory, DruckerPragerUpperLimitAgainstItsDefinition )
{
    const double rho = 2000, a = 400;
    for ( double phi_deg : { 10.0, 20.0, 30.0, 40.0, 50.0, 70.0 } )
    {
        const double phi = phi_deg * units::pi / 180;
        const double s = druckerPragerSlope( phi );
        const double closed = kappaUpperDruckerPrager( phi );
        // SPEC's form 3s / (1/sqrt 3 + 2 s).
        EXPECT_NEAR( closed * closed, 3 * s / ( 1 / std::sqrt( 3.0 ) + 2 * s ), 1e-14 );
        // Independent: bisection on w for sqrt(J2) = -s I1 with the volume-averaged stresses.
        auto excess = [&]( double w )
        {
            const auto sg = volumeAveragedStress( rho, a, w );
            const double i1 = sg[0] + sg[1] + sg[2], m = i1 / 3;
            const double j2 =
                0.5 * ( ( sg[0] - m ) * ( sg[0] - m ) + ( sg[1] - m ) * ( sg[1] - m ) + ( sg[2] - m ) * ( sg[2] - m ) );
            return std::sqrt( j2 ) + s * i1; // > 0: beyond the yield surface
        };
        const double w_ref = std::sqrt( 4 * units::pi * units::G * rho / 3 );
        EXPECT_NEAR( firstPositive( excess, 0, w_ref ) / w_ref, closed, 1e-9 ) << phi_deg;
        // Mohr-Coulomb on the same averages (Holsapple 2004's envelope; the paper's footnote 8: both
        // criteria give essentially the same answer): for a sphere exactly the same, since
        // sigma_xx = sigma_yy > sigma_zz lies on the compression meridian where the cone touches.
        auto mc = [&]( double w )
        {
            const auto sg = volumeAveragedStress( rho, a, w );
            const double hi_s = std::max( { sg[0], sg[1], sg[2] } ), lo_s = std::min( { sg[0], sg[1], sg[2] } );
            return hi_s - lo_s + ( hi_s + lo_s ) * std::sin( phi );
        };
        EXPECT_NEAR( firstPositive( mc, 0, w_ref ) / w_ref, closed, 1e-9 ) << phi_deg;
    }
    // Limits: no strength, no spin; the orbital rate at 90 degrees.
    EXPECT_NEAR( kappaUpperDruckerPrager( 0.0 ), 0.0, 1e-15 );
    EXPECT_NEAR( kappaUpperDruckerPrager( units::pi / 2 ), 1.0, 1e-15 );
}

TEST( ContinuumTheory, ElasticSpinningSphereSolvesNavierAndIsTractionFree )
{
    ElasticSphere e;
    e.rho = 2100;
    e.R = 400;
    e.nu = 0.25;
    e.E = 1e7;
    e.w = 0.8 * std::sqrt( 4 * units::pi * units::G * e.rho / 3 );
    const double lam = e.E * e.nu / ( ( 1 + e.nu ) * ( 1 - 2 * e.nu ) ), mu = e.E / ( 2 * ( 1 + e.nu ) );
    // Stress by central differences of the displacement (independent of the closed forms).
    const double h = 1e-2;
    auto stress = [&]( const Vec3& x )
    {
        double grad[3][3];
        for ( int j = 0; j < 3; ++j )
        {
            Vec3 p = x, m = x;
            p[j] += h;
            m[j] -= h;
            const Vec3 d = ( 1.0 / ( 2 * h ) ) * ( e.displacement( p ) - e.displacement( m ) );
            for ( int i = 0; i < 3; ++i )
                grad[i][j] = d[i];
        }
        const double div = grad[0][0] + grad[1][1] + grad[2][2];
        std::array<double, 9> s{};
        for ( int i = 0; i < 3; ++i )
            for ( int j = 0; j < 3; ++j )
                s[3 * i + j] = ( i == j ? lam * div : 0.0 ) + mu * ( grad[i][j] + grad[j][i] );
        return s;
    };
    const double scale = e.rho * 4 * units::pi / 3 * units::G * e.rho * e.R * e.R; // rho g R
    // Centre: the closed forms (and Love's value without spin).
    const auto c = e.centreStress();
    const auto s0 = stress( Vec3() );
    EXPECT_NEAR( s0[0] / scale, c[0] / scale, 1e-6 );
    EXPECT_NEAR( s0[8] / scale, c[1] / scale, 1e-6 );
    ElasticSphere still = e;
    still.w = 0;
    EXPECT_NEAR( still.centreStress()[0] / scale, -( 3 - e.nu ) / ( 10 * ( 1 - e.nu ) ), 1e-12 );
    EXPECT_NEAR( still.centreStress()[1] / scale, -( 3 - e.nu ) / ( 10 * ( 1 - e.nu ) ), 1e-12 );
    // Traction-free surface and equilibrium div(sigma) + b = 0 inside, at random points.
    Random r( 21 );
    const double A = 2 * units::pi / 3 * units::G * e.rho - 0.5 * e.w * e.w, B = 2 * units::pi / 3 * units::G * e.rho;
    for ( int k = 0; k < 50; ++k )
    {
        Vec3 n( gauss( r ), gauss( r ), gauss( r ) );
        n *= 1.0 / norm( n );
        const auto s = stress( e.R * n );
        for ( int i = 0; i < 3; ++i )
            EXPECT_NEAR( ( s[3 * i] * n.x + s[3 * i + 1] * n.y + s[3 * i + 2] * n.z ) / scale, 0.0, 1e-6 );
        const Vec3 x = ( 0.8 * e.R * r.uniform() ) * n;
        const double hh = 1.0;
        for ( int i = 0; i < 3; ++i )
        {
            double div = 0;
            for ( int j = 0; j < 3; ++j )
            {
                Vec3 p = x, m = x;
                p[j] += hh;
                m[j] -= hh;
                div += ( stress( p )[3 * i + j] - stress( m )[3 * i + j] ) / ( 2 * hh );
            }
            const double b = -e.rho * 2 * ( i < 2 ? A : B ) * x[i];
            EXPECT_NEAR( ( div + b ) / ( scale / e.R ), 0.0, 1e-4 ) << i;
        }
    }
}

// The lower limit from its definition: bisection on kappa^2 for the first yield of the centre stress
// field (ElasticSphere::centreStress) under a given criterion, excess(sigma_xx, sigma_zz) >= 0.
template <class Criterion>
double centreYieldByBisection( double nu, Criterion excess )
{
    const double rho = 2000, R = 1000, w_ref = std::sqrt( 4 * units::pi * units::G * rho / 3 );
    auto at = [&]( double k2 )
    {
        ElasticSphere e;
        e.rho = rho;
        e.R = R;
        e.nu = nu;
        e.w = std::sqrt( k2 ) * w_ref;
        const auto c = e.centreStress();
        return excess( c[0], c[1] );
    };
    const double lo = 0, hi = 4; // kappa^2 may exceed 1 for large nu and phi
    EXPECT_LT( at( lo ), 0.0 );
    EXPECT_GT( at( hi ), 0.0 );
    return std::sqrt( firstPositive( at, lo, hi ) );
}

TEST( ContinuumTheory, LowerLimitClosedFormIsTheCentreYieldUnderBothCriteria )
{
    for ( double nu : { 0.0, 0.2, 0.25, 0.3, 0.45 } )
        for ( double phi_deg = 10; phi_deg <= 80; phi_deg += 10 )
        {
            const double phi = phi_deg * units::pi / 180, s = druckerPragerSlope( phi );
            // Drucker-Prager, sqrt(J2) + s I1 with s of the circumscribing cone.
            const double dp =
                centreYieldByBisection( nu, [&]( double sx, double sz )
                                        { return std::abs( sx - sz ) / std::sqrt( 3.0 ) + s * ( 2 * sx + sz ); } );
            // Mohr-Coulomb, Eq. (18) with Y = 0: sigma_max - sigma_min + (sigma_max + sigma_min) sin(phi).
            const double mc = centreYieldByBisection(
                nu, [&]( double sx, double sz )
                { return std::max( sx, sz ) - std::min( sx, sz ) + ( sx + sz ) * std::sin( phi ); } );
            EXPECT_NEAR( kappaLowerCentreYield( phi, nu ), dp, 1e-12 ) << nu << " " << phi_deg;
            EXPECT_NEAR( kappaLowerCentreYield( phi, nu ), mc, 1e-12 ) << nu << " " << phi_deg;
        }
    // The limits of the closed form: no strength, no spin; phi = 90 deg stays below kappa = 1
    // (the centre cannot take tension: (3 - nu)(7 + 5 nu) < 5 (1 - nu)(3 + 2 nu) + 9 + 7 nu).
    EXPECT_EQ( kappaLowerCentreYield( 0.0, 0.25 ), 0.0 );
    EXPECT_NEAR( kappaLowerCentreYield( units::pi / 2, 0.25 ), std::sqrt( 22.6875 / 23.875 ), 1e-12 );
}

TEST( ContinuumTheory, LowerLimitLiesBelowTheUpperLimit )
{
    for ( double phi_deg : { 20.0, 30.0, 40.0 } )
    {
        const double phi = phi_deg * units::pi / 180;
        const double lo = kappaLowerCentreYield( phi ), hi = kappaUpperDruckerPrager( phi );
        std::printf( "phi = %.0f deg: kappa lower (centre, elastic, nu = 0.25) %.4f, upper (volume average) %.4f\n",
                     phi_deg, lo, hi );
        EXPECT_GT( lo, 0.0 );
        EXPECT_LT( lo, hi );
    }
    // Stronger material, later yield.
    EXPECT_LT( kappaLowerCentreYield( 0.4 ), kappaLowerCentreYield( 0.6 ) );
}

TEST( CreepTest, EveryVerdictGivesItsTrendsWithTheirFloors )
{
    // A stable hold says how far below its floors it was: eta_B falling by 1e-4 over the hold (2/3 of
    // it, ~6.7e-5, analysed: a third of the 2e-4 floor) is stable, and its trend fields carry that fall.
    const Hold h = hold( 12, 0, -1e-4, 0 );
    const CreepVerdict v = creepTest( h.t, h.theta, h.eta, h.cn );
    EXPECT_FALSE( v.creeping ) << v.reason;
    const double analysed_s = 20000.0 * 2 / 3;
    EXPECT_NEAR( v.eta_b.change, -6.7e-5, 4 * v.eta_b.stderr_slope * analysed_s ); // within 4 standard errors
    EXPECT_LT( 4 * v.eta_b.stderr_slope * analysed_s, 2e-4 );                      // ... which are below the floor
    EXPECT_EQ( creepTrendsCsvHeader(),
               "theta_max_change_deg,theta_max_t,eta_b_change,eta_b_t,coordination_change,coordination_t" );
    std::vector<double> fields;
    std::stringstream csv( creepTrendsCsv( v ) );
    for ( std::string f; std::getline( csv, f, ',' ); )
        fields.push_back( std::stod( f ) );
    ASSERT_EQ( fields.size(), 6u );
    EXPECT_NEAR( fields[0], v.theta_max.change, 1e-3 * std::abs( v.theta_max.change ) + 1e-12 );
    EXPECT_NEAR( fields[2], v.eta_b.change, 1e-3 * std::abs( v.eta_b.change ) );
    EXPECT_NEAR( fields[3], v.eta_b.t, 1e-2 * std::abs( v.eta_b.t ) );
    EXPECT_NEAR( fields[4], v.coordination.change, 1e-3 * std::abs( v.coordination.change ) + 1e-12 );
    const std::string text = creepTrendsText( v );
    EXPECT_NE( text.find( "floor 0.0002" ), std::string::npos ) << text;
    EXPECT_NE( text.find( "floor 0.5" ), std::string::npos ) << text;
    EXPECT_NE( text.find( "floor 0.02" ), std::string::npos ) << text;
}

TEST( CreepTest, ASphereLeavingTheSurfaceIsALiftOff )
{
    // liftOffTime: the first row at which the farthest sphere lies 5% beyond where it was at the start
    // (HCP-10k at 2.44 h: frozen for 55,000 s, then spheres leave the surface).
    std::vector<double> t, far;
    for ( int k = 0; k <= 200; ++k )
    {
        t.push_back( 1000.0 + 300.0 * k );
        far.push_back( 413.0 * ( 1 + ( k >= 150 ? 0.0021 * ( k - 149 ) : 1e-9 * ( k % 3 ) ) ) );
    }
    // 413 (1 + 0.0021 (k - 149)) > 413 x 1.05 from k = 173 on (0.0504): 300 s x 173 after the first row.
    EXPECT_DOUBLE_EQ( liftOffTime( t, far ), 300.0 * 173 );
    EXPECT_DOUBLE_EQ( liftOffTime( t, far, 0.01 ), 300.0 * 154 );
    std::vector<double> frozen( far.size(), 413.0 );
    EXPECT_TRUE( std::isnan( liftOffTime( t, frozen ) ) );
    EXPECT_TRUE( std::isnan( liftOffTime( {}, {} ) ) );
}
