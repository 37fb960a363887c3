// Spin-up runs: the spin path, the spin controller (period held, disruption detected, restart
// bitwise, branch checkpoints). (Voronoi packing, principal axes and the granular stress:
// test_granular_stress.cpp.)
#include "analysis/DidymosModel.hpp"
#include "analysis/GranularStress.hpp"
#include "analysis/PrincipalAxes.hpp"
#include "analysis/ShapeIO.hpp"
#include "analysis/VoronoiCells.hpp"
#include "core/Error.hpp"
#include "core/Hdf5File.hpp"
#include "core/Units.hpp"
#include "core/app/pile/HcpLattice.hpp"
#include "core/app/pile/PileBuilder.hpp"
#include "core/app/run/RunDriver.hpp"
#include "core/app/run/SpinLimits.hpp"
#include "core/app/run/SpinPath.hpp"
#include "kernels/RigidBody.hpp"

#include "SpinRig.hpp"
#include "TestHelpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace rubble;
using namespace rubble::test;
namespace fs = std::filesystem;

TEST( SpinPath, Table5PathOne )
{
    const SpinPath p( SpinPath::ThreePhase{} );
    EXPECT_DOUBLE_EQ( p.periodHours( 0 ), 5.0 );
    EXPECT_DOUBLE_EQ( p.periodHours( 700 ), 5.0 );
    EXPECT_DOUBLE_EQ( p.periodHours( 700 + 3500 ), 4.0 ); // linear in T
    EXPECT_DOUBLE_EQ( p.periodHours( 7700 ), 3.0 );
    // Six stages of 47500 s, five rests of 7000 s; T falls by 0.74/6 h per stage.
    const double step = ( 3.0 - 2.26 ) / 6.0;
    EXPECT_NEAR( p.periodHours( 7700 + 47500 ), 3.0 - step, 1e-12 );
    EXPECT_NEAR( p.periodHours( 7700 + 47500 + 7000 ), 3.0 - step, 1e-12 ); // a rest
    EXPECT_NEAR( p.periodHours( 7700 + 2 * 47500 + 7000 ), 3.0 - 2 * step, 1e-12 );
    EXPECT_NEAR( p.endOfSpinUp(), 7700 + 320000, 1e-9 );
    EXPECT_NEAR( p.periodHours( 1e6 ), 2.26, 1e-12 );
    const SpinPath t( { 0, 100, 200 }, { 4, 3, 3 }, "test" );
    EXPECT_DOUBLE_EQ( t.periodHours( 50 ), 3.5 );
    EXPECT_DOUBLE_EQ( t.omega( 300 ), 2 * units::pi / ( 3 * 3600 ) );
    EXPECT_THROW( SpinPath( { 0, 0 }, { 4, 3 }, "bad" ), InputError );
}

// The spin control's one-pass shed-and-sum (kernels/RigidBody.hpp) gives the membership, the count
// and the 17 body sums of updateMembership followed by sumBody, to the bit.
TEST( RigidBody, ShedAndSumInOnePassEqualsTheTwoPasses )
{
    using Exec = Kokkos::DefaultExecutionSpace;
    using Mem = Exec::memory_space;
    const Index n = 5000;
    HostState h( n );
    std::uint64_t seed = 12345;
    auto uniform = [&]
    {
        seed = seed * 6364136223846793005ULL + 1442695040888963407ULL;
        return static_cast<double>( seed >> 11 ) * 0x1.0p-53 * 2.0 - 1.0;
    };
    auto member_h = Kokkos::View<std::uint8_t*, Kokkos::HostSpace>( "member", n );
    for ( Index i = 0; i < n; ++i )
    {
        for ( int d = 0; d < 3; ++d )
        {
            h.x( i, d ) = 100.0 * uniform();
            h.v( i, d ) = uniform();
            h.omega( i, d ) = 0.01 * uniform();
        }
        h.mass( i ) = 2.0 + uniform();
        h.inertia( i ) = 5.0 + uniform();
        member_h( i ) = i % 7 != 0; // some already shed
    }
    const ParticleState<Mem> s = copyState<Mem>( h );
    const Vec3 c( 3.0, -2.0, 1.0 );
    const double r_shed = 120.0; // past it: the corners of the cube
    auto two = Kokkos::View<std::uint8_t*, Mem>( "two", n ), one = Kokkos::View<std::uint8_t*, Mem>( "one", n );
    Kokkos::deep_copy( two, member_h );
    Kokkos::deep_copy( one, member_h );
    const Index kept_two = updateMembership( Exec(), s, two, c, r_shed );
    const BodySums sums_two = sumBody( Exec(), s, Kokkos::View<const std::uint8_t*, Mem>( two ) );
    Index kept_one = 0;
    const BodySums sums_one = shedAndSumBody( Exec(), s, one, c, r_shed, kept_one );
    EXPECT_EQ( kept_one, kept_two );
    EXPECT_GT( kept_two, n / 2 );
    EXPECT_LT( kept_two, Index( n * 6 / 7 ) - 100 ) << "some members must be shed by the call";
    for ( int k = 0; k < 17; ++k )
        EXPECT_EQ( sums_one.v[k], sums_two.v[k] ) << "sum " << k;
    const auto two_h = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), two );
    const auto one_h = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), one );
    for ( Index i = 0; i < n; ++i )
        ASSERT_EQ( one_h( i ), two_h( i ) ) << i;
}

TEST( SpinController, HoldsThePeriodOnThePathAndRestartsBitwise )
{
    const std::string pile = smallPile();
    const auto straight = spinDir( "straight" ), split = spinDir( "split" );
    auto config = [&]( const std::string& dir )
    {
        Config c = spinRun( dir, pile );
        c.set( "spin.period_start_h=5" );
        c.set( "spin.period_inter_h=3.5" );
        c.set( "spin.period_final_h=3" );
        c.set( "spin.time_start_s=500" );
        c.set( "spin.time_inter_s=1500" );
        c.set( "spin.time_final_s=3000" );
        c.set( "spin.rests=1" );
        c.set( "spin.rest_s=500" );
        c.set( "run.t_end_s=4000" );
        c.set( "output.checkpoint_interval_s=1000" );
        return c;
    };
    RunOptions o;
    o.quiet = true;
    const RunSummary full = runSimulation( config( straight ), o );
    // Held on the path: the body's own w = I^-1 L (computed here from the particles) against the
    // path, at the end of the run (mid-stage, T changing).
    const SnapshotData end = readSnapshot( full.last_snapshot );
    const SpinPath path = SpinPath::fromConfig( config( straight ) );
    const Vec3 w = bodyOmega( end.particles );
    EXPECT_NEAR( norm( w ) / path.omega( end.meta.time_s ), 1.0, 1e-4 );
    EXPECT_GT( w.z / norm( w ), 0.999 ); // about the largest-moment axis (z)
    const auto disrupted = column( straight, "disrupted" );
    EXPECT_EQ( disrupted.back(), 0.0 );
    const auto eta = column( straight, "eta_b" );
    EXPECT_GT( eta.back(), 0.6 );

    Config first = config( split );
    first.set( "run.max_steps=2345" );
    runSimulation( first, o );
    RunOptions resume = o;
    resume.resume_latest = true;
    const RunSummary rest = runSimulation( config( split ), resume );
    ASSERT_EQ( rest.final_step, full.final_step );
    const SnapshotData a = readSnapshot( full.last_checkpoint, true ), b = readSnapshot( rest.last_checkpoint, true );
    for ( Index i = 0; i < a.particles.numOwned(); ++i )
        for ( int d = 0; d < 3; ++d )
        {
            ASSERT_EQ( a.particles.x( i, d ), b.particles.x( i, d ) );
            ASSERT_EQ( a.particles.v( i, d ), b.particles.v( i, d ) );
            ASSERT_EQ( a.particles.omega( i, d ), b.particles.omega( i, d ) );
        }
    EXPECT_TRUE( a.checkpoint == b.checkpoint );
}

TEST( SpinController, FrictionlessPileSpunTooFastIsDetectedAsDisrupted )
{
    const std::string dir = spinDir( "disrupt" );
    Config c = spinRun( dir, smallPile() );
    c.set( "contact.mu_s=0" );
    c.set( "contact.mu_t=0" );
    c.set( "contact.mu_r=0" );
    c.set( "spin.period_start_h=4" );
    c.set( "spin.period_inter_h=2" );
    c.set( "spin.period_final_h=1.2" ); // far beyond the 2.3 h at which a fluid body of 2100 kg/m^3 sheds
    c.set( "spin.time_start_s=200" );
    c.set( "spin.time_inter_s=1000" );
    c.set( "spin.time_final_s=2000" );
    c.set( "spin.rests=0" );
    c.set( "spin.stop_after_disruption_s=400" );
    c.set( "run.t_end_s=8000" );
    RunOptions o;
    o.quiet = true;
    const RunSummary s = runSimulation( c, o );
    const auto disrupted = column( dir, "disrupted" );
    EXPECT_EQ( disrupted.back(), 1.0 );
    EXPECT_LT( s.final_time_s, 8000.0 ); // stopped after the disruption
    // Once free, the body spins down as it spreads: its period is above the path's.
    const auto measured = column( dir, "spin_period_h" ), target = column( dir, "spin_period_target_h" );
    EXPECT_GT( measured.back(), target.back() );
}

// One particle that leaves the pile is shedding, not a global disruption (the ~2k HCP ladder pile:
// its tip sphere lifted off at 2.39 h, the whole system's b/a fell 0.99 -> 0.89 and the run stopped
// holding the spin of an intact body). The disruption test looks at the main body's axis ratios;
// the diagnostics' b/a (the paper's, shed particles included) still shows the escape.
TEST( SpinController, OneEscapingParticleIsNotAGlobalDisruption )
{
    const std::string dir = spinDir( "one_escapes" );
    SnapshotData original = readSnapshot( smallPile(), false );
    HostState& h = original.particles;
    double m = 0;
    Vec3 c;
    for ( Index i = 0; i < h.numOwned(); ++i )
    {
        m += h.mass( i );
        c += h.mass( i ) * Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) );
    }
    c = ( 1.0 / m ) * c;
    Index far = 0;
    double r_far = 0;
    for ( Index i = 0; i < h.numOwned(); ++i )
    {
        const double r = norm( Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) ) - c );
        if ( r > r_far )
        {
            r_far = r;
            far = i;
        }
    }
    // Launched radially at twice the escape speed.
    const Vec3 out = ( 1.0 / r_far ) * ( Vec3( h.x( far, 0 ), h.x( far, 1 ), h.x( far, 2 ) ) - c );
    const double v = 2.0 * std::sqrt( 2.0 * units::G * m / r_far );
    for ( int d = 0; d < 3; ++d )
        h.v( far, d ) = v * out[d];
    const std::string pile = dir + "/pile.h5";
    // With the pile's configuration and its shape (the analysis bounds the Voronoi cells by it).
    const TriangleMesh shape = readShapeGroup( smallPile(), "/shape" );
    writeSnapshot( pile, h, original.meta, nullptr, [&]( Hdf5File& f ) { writeShapeGroup( f, "/shape", shape ); } );
    Config cfg = spinRun( dir + "/run", pile );
    cfg.set( "run.t_end_s=3000" );
    RunOptions o;
    o.quiet = true;
    runSimulation( cfg, o );
    const auto ba = column( dir + "/run", "b_over_a" );
    double lowest = ba.front();
    for ( double x : ba )
        lowest = std::min( lowest, x );
    ASSERT_LT( lowest, ba.front() - 0.1 ) << "the escape must show in the whole system's b/a";
    EXPECT_EQ( column( dir + "/run", "disrupted" ).back(), 0.0 );
}

TEST( SpinController, BranchCheckpointsStartHoldRuns )
{
    const std::string pile = smallPile();
    const auto spin = spinDir( "branch" ), hold = spinDir( "hold" );
    Config c = spinRun( spin, pile );
    c.set( "spin.period_start_h=4" );
    c.set( "spin.period_inter_h=3" );
    c.set( "spin.period_final_h=2.9" );
    c.set( "spin.time_start_s=200" );
    c.set( "spin.time_inter_s=800" );
    c.set( "spin.time_final_s=1000" );
    c.set( "spin.rests=0" );
    c.set( "spin.branch_period_min_h=2.9" );
    c.set( "spin.branch_period_max_h=2.98" );
    c.set( "run.t_end_s=2200" );
    RunOptions o;
    o.quiet = true;
    runSimulation( c, o );
    // One branch per 0.01 h mark in the window, each at the step where the path crossed it.
    const SpinPath path = SpinPath::fromConfig( c );
    for ( const char* mark : { "2.9800", "2.9500", "2.9000" } )
    {
        const std::string f = spin + "/branch_T" + mark + "h.h5";
        ASSERT_TRUE( fs::exists( f ) ) << f;
        const SnapshotData b = readSnapshot( f, true );
        const double T = path.periodHours( b.meta.time_s );
        EXPECT_LE( T, std::stod( mark ) + 1e-12 );
        EXPECT_GT( T, std::stod( mark ) - 2e-4 ); // within one step's change (1.65 s x 1e-4 h/s)
    }
    EXPECT_FALSE( fs::exists( spin + "/branch_T3.0000h.h5" ) ); // outside the window
    // A hold run from the 2.95 h branch: the period stays there.
    const SnapshotData b = readSnapshot( spin + "/branch_T2.9500h.h5", true );
    Config h = c;
    h.set( "output.dir=" + hold );
    h.set( "spin.branch_period_max_h=0" );
    char t_hold[64];
    std::snprintf( t_hold, sizeof t_hold, "%.17g", b.meta.time_s );
    h.set( std::string( "spin.hold_from_s=" ) + t_hold );
    h.set( "run.t_end_s=" + std::to_string( b.meta.time_s + 1000 ) );
    RunOptions r = o;
    r.restart_path = spin + "/branch_T2.9500h.h5";
    const RunSummary s = runSimulation( h, r );
    EXPECT_GT( s.steps, 0u );
    const auto t = column( hold, "time_s" ), T = column( hold, "spin_period_target_h" );
    const double T_hold = path.periodHours( b.meta.time_s );
    for ( std::size_t k = 0; k < t.size(); ++k )
        if ( t[k] > b.meta.time_s )
        {
            EXPECT_DOUBLE_EQ( T[k], T_hold );
        }
    const SnapshotData end = readSnapshot( s.last_snapshot );
    EXPECT_NEAR( norm( bodyOmega( end.particles ) ) / ( 2 * units::pi / ( T_hold * 3600 ) ), 1.0, 1e-4 );
    EXPECT_NE( spinLimitsReport( hold + "/diagnostics.h5", h ).find( "creep test over the hold" ), std::string::npos );
}

TEST( SpinController, AFinishedSpinUpResumedEndsCleanlyWithItsFiles )
{
    // Issue 15 item 1: `--resume` of a finished run (newest checkpoint at t_end, analysis on) went
    // through the analysis of a restored state without contact lists and crashed (signal 11), so a
    // study hold killed between its last checkpoint and job.done failed on every rerun.
    const std::string pile = smallPile();
    const auto dir = spinDir( "resume_finished" );
    Config c = spinRun( dir, pile );
    c.set( "run.t_end_s=600" );
    RunOptions o;
    o.quiet = true;
    const RunSummary first = runSimulation( c, o );
    RunOptions again = o;
    again.resume_latest = true;
    const auto rows = column( dir, "time_s" ).size();
    const RunSummary second = runSimulation( c, again );
    EXPECT_EQ( second.steps, 0u );
    EXPECT_EQ( second.final_step, first.final_step );
    EXPECT_EQ( second.last_snapshot, first.last_snapshot );
    EXPECT_EQ( column( dir, "time_s" ).size(), rows );
    // Without its final snapshot the resumed run writes one; the analysis of a state that has not
    // been stepped leaves the contact-based fields unknown (NaN), never made up.
    fs::remove( first.last_snapshot );
    const RunSummary third = runSimulation( c, again );
    EXPECT_EQ( third.steps, 0u );
    EXPECT_TRUE( fs::exists( first.last_snapshot ) );
}

// contact.calibrate_stiffness_at_s: the automatic k_N comes from a load estimate (the static central
// pressure on the largest sphere, one contact) that a pile can miss: a random pile by 2-3x, force
// chains carrying more than the mean (docs/spinup.md, "Convergence"); here a cloud that collapses
// into a pile far denser than the cloud the estimate was made on. The step that reaches the
// calibration time raises k_N to the overlap target, the time step shrinking with it. A restart
// across it gives the same bits; a lattice within its target keeps its k_N and its bits.
TEST( Stiffness, CalibrationRaisesAMissedAutomaticKnToTheOverlapTarget )
{
    auto cloud = [&]( const std::string& dir, double calibrate_at_s )
    {
        Config c = spinRun( dir, "" ); // (its outputs and gravity; a cloud, not spun)
        c.set( "initial.kind=cloud" );
        c.set( "spin.enabled=false" );
        c.set( "initial.n_particles=150" );
        c.set( "initial.particle_radius_m=8" );
        c.set( "initial.cloud_radius_m=70" );
        c.set( "initial.total_mass_kg=6.43e8" ); // grains of ~2000 kg/m^3; free fall ~3200 s
        c.set( "contact.overlap_target_fraction=0.0025" );
        c.set( "contact.overlap_warn_fraction=0.5" ); // the collapse at the cloud's stiffness
        c.set( "contact.overlap_stop_fraction=0.5" );
        c.set( "contact.calibrate_stiffness_at_s=" + std::to_string( calibrate_at_s ) );
        c.set( "run.t_end_s=36000" );
        c.set( "output.diagnostics_interval_s=500" );
        return c;
    };
    RunOptions o;
    o.quiet = true;
    auto finalCheckpoint = []( const RunSummary& s ) { return readSnapshot( s.last_checkpoint, true ); };
    auto kN = []( const SnapshotData& d ) { return d.checkpoint.modules.at( "contact" ).at( 0 ); };
    auto overlapAfter = [&]( const std::string& dir, double t0 )
    {
        const auto t = column( dir, "time_s" ), ov = column( dir, "max_overlap_over_rmin" );
        double most = 0;
        for ( std::size_t k = 0; k < t.size(); ++k )
            if ( t[k] >= t0 )
                most = std::max( most, ov[k] );
        return most;
    };
    auto expectSameBits = []( const SnapshotData& a, const SnapshotData& b )
    {
        ASSERT_EQ( a.particles.numOwned(), b.particles.numOwned() );
        for ( Index i = 0; i < a.particles.numOwned(); ++i )
            for ( int d = 0; d < 3; ++d )
                ASSERT_EQ( a.particles.x( i, d ), b.particles.x( i, d ) ) << "particle " << i;
    };

    const std::string soft = spinDir( "calibrate_off" ), calibrated = spinDir( "calibrate_on" );
    const SnapshotData off = finalCheckpoint( runSimulation( cloud( soft, 0.0 ), o ) );
    const SnapshotData on = finalCheckpoint( runSimulation( cloud( calibrated, 24000.0 ), o ) );
    // Without the calibration the settled pile is well above its target.
    const double missed = overlapAfter( soft, 12000.0 );
    EXPECT_GT( missed, 2.0 * 0.0025 ) << "the load estimate was meant to miss";
    // With it, k_N is raised by the miss, the time step by its square root, and once the pile has
    // settled again the overlap is at the target.
    const double factor = kN( on ) / kN( off );
    EXPECT_NEAR( factor, missed / 0.0025, 0.2 * factor );
    EXPECT_NEAR( on.meta.dt_s, off.meta.dt_s / std::sqrt( factor ), 1e-12 * off.meta.dt_s );
    EXPECT_LT( overlapAfter( calibrated, 30000.0 ), 1.2 * 0.0025 );

    // Resumed from a checkpoint inside the window the calibration reads (12,000-24,000 s): the same
    // k_N, time step and bits as the straight run.
    const std::string split = spinDir( "calibrate_split" );
    Config first = cloud( split, 24000.0 );
    first.set( "run.max_steps=12345" ); // (t ~ 17,600 s: a whole step, on the straight run's grid)
    runSimulation( first, o );
    RunOptions resume = o;
    resume.resume_latest = true;
    const SnapshotData again = finalCheckpoint( runSimulation( cloud( split, 24000.0 ), resume ) );
    EXPECT_EQ( kN( again ), kN( on ) );
    EXPECT_EQ( again.meta.dt_s, on.meta.dt_s );
    expectSameBits( again, on );

    // A lattice pile within its target keeps its k_N and its bits.
    auto lattice = [&]( const std::string& dir, double calibrate_at_s )
    {
        Config c = spinRun( dir, smallPile() );
        c.set( "contact.overlap_target_fraction=0.0025" );
        c.set( "contact.calibrate_stiffness_at_s=" + std::to_string( calibrate_at_s ) );
        c.set( "run.t_end_s=2000" );
        c.set( "analysis.enabled=false" );
        return c;
    };
    const SnapshotData plain = finalCheckpoint( runSimulation( lattice( spinDir( "calibrate_none" ), 0.0 ), o ) );
    const SnapshotData kept = finalCheckpoint( runSimulation( lattice( spinDir( "calibrate_within" ), 1000.0 ), o ) );
    EXPECT_EQ( kN( kept ), kN( plain ) );
    expectSameBits( kept, plain );
}
