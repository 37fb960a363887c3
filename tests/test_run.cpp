// The run driver end to end: outputs, energy, restart against no restart (bitwise), refusal to
// overwrite, the safety stop with a checkpoint, and the gravity refresh in seconds.
#include "core/Error.hpp"
#include "core/FolderLock.hpp"
#include "core/Hdf5File.hpp"
#include "core/Snapshot.hpp"
#include "core/app/run/RunDriver.hpp"
#include "core/app/run/RunFolder.hpp"
#include "core/app/run/RunHealth.hpp"
#include "kernels/Reductions.hpp"

#include "TestHelpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace rubble;
namespace fs = std::filesystem;

namespace
{
std::string freshDir( const std::string& name ) { return test::freshDir( "run_" + name ); }

// A cold self-gravitating cloud, gravity only (energy is conserved).
Config smallRun( const std::string& dir )
{
    Config c;
    c.set( "contact.enabled=false" );
    c.set( "initial.n_particles=150" );
    c.set( "initial.cloud_radius_m=200" );
    c.set( "initial.total_mass_kg=1e11" );
    c.set( "initial.particle_radius_m=8" ); // pair time sqrt((2r)^3/(G m)) ~ 270 s >> dt
    c.set( "run.dt_s=5" );
    c.set( "run.t_end_s=400" );
    c.set( "output.snapshot_interval_s=100" );
    c.set( "output.checkpoint_interval_s=200" );
    c.set( "output.diagnostics_interval_s=50" );
    c.set( "output.dir=" + dir );
    return c;
}

// Every piece of state at once: spheres falling under 1 g onto a floor, full contact model, with
// self-gravity refreshed every 3 steps.
Config pileRun( const std::string& dir )
{
    Config c;
    c.set( "initial.n_particles=150" );
    c.set( "initial.cloud_radius_m=8" );
    c.set( "initial.particle_radius_m=1" );
    c.set( "initial.total_mass_kg=1.26e6" );
    c.set( "gravity.refresh_steps=3" );
    c.set( "gravity.external_z_m_s2=-9.81" );
    c.set( "walls.kind=\"floor\"" );
    c.set( "walls.floor_z_m=-9" );
    c.set( "contact.k_n_N_m=2e8" );
    c.set( "contact.overlap_stop_fraction=0.5" ); // impacts at ~13 m/s; not a physics test
    c.set( "contact.overlap_warn_fraction=0.5" );
    c.set( "run.t_end_s=4" );
    c.set( "output.snapshot_interval_s=1" );
    c.set( "output.checkpoint_interval_s=2" );
    c.set( "output.diagnostics_interval_s=0.1" );
    c.set( "output.dir=" + dir );
    return c;
}

void expectSameParticles( const HostState& a, const HostState& b )
{
    ASSERT_EQ( a.numOwned(), b.numOwned() );
    for ( Index i = 0; i < a.numOwned(); ++i )
        for ( int d = 0; d < 3; ++d )
        {
            ASSERT_EQ( a.x( i, d ), b.x( i, d ) ) << "particle " << i;
            ASSERT_EQ( a.v( i, d ), b.v( i, d ) ) << "particle " << i;
            ASSERT_EQ( a.force( i, d ), b.force( i, d ) ) << "particle " << i;
        }
}
} // namespace

TEST( Run, WritesOutputsAndConservesEnergy )
{
    const auto dir = freshDir( "outputs" );
    RunOptions o;
    o.quiet = true;
    const RunSummary s = runSimulation( smallRun( dir ), o );
    EXPECT_EQ( s.final_step, 80u );
    EXPECT_DOUBLE_EQ( s.final_time_s, 400.0 );
    for ( const char* f : { "snap_0000000000.h5", "snap_0000000020.h5", "snap_0000000080.h5", "snap_0000000080.xmf",
                            "snapshots.xmf", "checkpoint_0000000080.h5", "diagnostics.h5" } )
        EXPECT_TRUE( fs::exists( fs::path( dir ) / f ) ) << f;
    EXPECT_FALSE( fs::exists( fs::path( dir ) / "checkpoint_0000000000.h5" ) ); // only the 2 newest are kept
    // Energy of the collapsing cloud: leapfrog at dt = 5 s, far below the pair time scale: 1e-4.
    Hdf5File f( s.diagnostics, Hdf5File::Mode::Read );
    const auto e = f.readDataset<double>( "/diagnostics/total_energy_J" );
    const auto t = f.readDataset<double>( "/diagnostics/time_s" );
    ASSERT_EQ( e.size(), 9u ); // t = 0, 50, ..., 400
    EXPECT_EQ( t.back(), 400.0 );
    EXPECT_LT( std::abs( e.back() - e.front() ) / std::abs( e.front() ), 1e-4 );
    // The configuration is in every output file.
    const SnapshotData snap = readSnapshot( s.last_snapshot );
    EXPECT_NE( snap.meta.config_toml.find( "n_particles = 150" ), std::string::npos );
}

// Both force sums (contact.force_sum): the scatter's owner groups, chosen from the run's first list
// (NeighbourList.hpp ScatterGroups), go into the checkpoint; a resumed run that chose them again
// from its own first list, a pile not a cloud, would sum in other groups (other bits).
TEST( Run, RestartIsBitwiseTheSameAsNoRestart )
{
    for ( const std::string force_sum : { "gather", "scatter" } )
    {
        SCOPED_TRACE( "contact.force_sum = " + force_sum );
        const auto straight = freshDir( "straight-" + force_sum ), split = freshDir( "split-" + force_sum );
        auto config = [&]( const std::string& dir )
        {
            Config c = pileRun( dir );
            c.set( "contact.force_sum=\"" + force_sum + "\"" );
            return c;
        };
        RunOptions o;
        o.quiet = true;
        const RunSummary full = runSimulation( config( straight ), o );

        Config first = config( split );
        first.set( "run.max_steps=5432" ); // stops between checkpoints and between gravity refreshes
        const RunSummary part = runSimulation( first, o );
        EXPECT_EQ( part.final_step, 5432u );
        RunOptions resume = o;
        resume.resume_latest = true;
        const RunSummary rest = runSimulation( config( split ), resume );
        EXPECT_EQ( rest.final_step, full.final_step );
        EXPECT_EQ( rest.steps, full.final_step - 5432u );

        const std::string last = "/checkpoint_" + std::string( 10 - std::to_string( full.final_step ).size(), '0' ) +
                                 std::to_string( full.final_step ) + ".h5";
        const SnapshotData a = readSnapshot( straight + last, true );
        const SnapshotData b = readSnapshot( split + last, true );
        expectSameParticles( a.particles, b.particles );
        EXPECT_GT( a.checkpoint.contacts.size(), 100u ); // a pile has formed: history was carried
        EXPECT_GT( a.checkpoint.walls.size(), 10u );
        EXPECT_EQ( a.checkpoint.modules.count( "contact_scatter_groups" ), force_sum == "scatter" ? 1u : 0u );
        EXPECT_TRUE( a.checkpoint == b.checkpoint );
        EXPECT_EQ( a.meta.time_s, b.meta.time_s );
        // The diagnostics table continues without duplicate rows.
        Hdf5File fa( straight + "/diagnostics.h5", Hdf5File::Mode::Read ),
            fb( split + "/diagnostics.h5", Hdf5File::Mode::Read );
        const auto ta = fa.readDataset<double>( "/diagnostics/time_s" ),
                   tb = fb.readDataset<double>( "/diagnostics/time_s" );
        const auto ea = fa.readDataset<double>( "/diagnostics/kinetic_energy_J" ),
                   eb = fb.readDataset<double>( "/diagnostics/kinetic_energy_J" );
        // The split run has one extra row: the final state of its first part.
        ASSERT_EQ( tb.size(), ta.size() + 1 );
        EXPECT_EQ( ta.back(), tb.back() );
        EXPECT_EQ( ea.back(), eb.back() );
    }
}

TEST( Run, ContactsSettleAPileAndReportTheirState )
{
    const auto dir = freshDir( "pile" );
    RunOptions o;
    o.quiet = true;
    const RunSummary s = runSimulation( pileRun( dir ), o );
    Hdf5File f( s.diagnostics, Hdf5File::Mode::Read );
    const auto cn = f.readDataset<double>( "/diagnostics/coordination_number" );
    const auto walls = f.readDataset<double>( "/diagnostics/wall_contacts" );
    EXPECT_EQ( cn.front(), 0.0 ); // a cloud of separated spheres
    EXPECT_GT( cn.back(), 1.0 );  // a spread heap on the (infinite) floor
    EXPECT_GT( walls.back(), 10.0 );
}

// walls.kind = "planes": a floor and four sides, the bed every DEM user sets up (issue 18). The same
// fall onto the floor alone spreads wider than the box; in the box no centre passes a side by more
// than the radius minus the largest overlap.
TEST( Run, PlaneWallsHoldAPileInABox )
{
    const double half = 9.5; // box half-width, m; particle radius 1 m
    auto boxed = [&]( const std::string& dir, bool walls )
    {
        Config c = pileRun( dir );
        c.set( "run.t_end_s=8" );
        if ( walls )
        {
            const std::string h = std::to_string( half );
            c.set( "walls.kind=planes" );
            // A normal of any length is normalised: the floor's is 3 long.
            c.set( "walls.planes=[[0, 0, -9, 0, 0, 3], [-" + h + ", 0, 0, 1, 0, 0], [" + h +
                   ", 0, 0, -1, 0, 0], [0, -" + h + ", 0, 0, 1, 0], [0, " + h + ", 0, 0, -1, 0]]" );
        }
        RunOptions o;
        o.quiet = true;
        const RunSummary s = runSimulation( c, o );
        return readSnapshot( s.last_snapshot, false );
    };
    auto widest = []( const SnapshotData& snap )
    {
        double w = 0;
        for ( Index i = 0; i < snap.particles.numOwned(); ++i )
            w = std::max( { w, std::abs( snap.particles.x( i, 0 ) ), std::abs( snap.particles.x( i, 1 ) ) } );
        return w;
    };
    const SnapshotData open = boxed( freshDir( "floor_only" ), false );
    const SnapshotData box = boxed( freshDir( "box" ), true );
    EXPECT_GT( widest( open ), half ) << "the test needs a heap that spreads past the box";
    EXPECT_LT( widest( box ), half - 0.95 ) << "a centre passed a side wall";
    double lowest = 1e300;
    for ( Index i = 0; i < box.particles.numOwned(); ++i )
        lowest = std::min( lowest, box.particles.x( i, 2 ) );
    EXPECT_GT( lowest, -9.0 + 0.95 );
    EXPECT_LT( lowest, -9.0 + 1.05 ); // resting on the floor

    Config bad = pileRun( freshDir( "bad_plane" ) );
    bad.set( "walls.kind=planes" );
    bad.set( "walls.planes=[[0, 0, -9, 0, 0, 1], [0, 0, 0, 0, 0, 0]]" );
    RunOptions o;
    o.quiet = true;
    const auto msg = test::errorOf( [&] { runSimulation( bad, o ); } );
    EXPECT_NE( msg.find( "walls.planes row 2 has normal (0.0, 0.0, 0.0)" ), std::string::npos ) << msg;
    Config none = pileRun( freshDir( "no_plane" ) );
    none.set( "walls.kind=planes" );
    EXPECT_NE( test::errorOf( [&] { runSimulation( none, o ); } ).find( "needs at least one row" ), std::string::npos );
    Config ignored = pileRun( freshDir( "ignored_plane" ) );
    ignored.set( "walls.planes=[[0, 0, -9, 0, 0, 1]]" );
    EXPECT_NE( test::errorOf( [&] { runSimulation( ignored, o ); } ).find( "set walls.kind = \"planes\"" ),
               std::string::npos );
}

TEST( Run, RefusesToOverwriteAnEarlierRun )
{
    const auto dir = freshDir( "overwrite" );
    RunOptions o;
    o.quiet = true;
    Config c = smallRun( dir );
    c.set( "run.max_steps=3" );
    runSimulation( c, o );
    try
    {
        runSimulation( c, o );
        FAIL() << "an earlier run was overwritten";
    }
    catch ( const InputError& e )
    {
        EXPECT_NE( std::string( e.what() ).find( "--resume" ), std::string::npos ) << e.what();
    }
    o.overwrite = true;
    EXPECT_NO_THROW( runSimulation( c, o ) );
}

TEST( Run, BlowUpStopsWithAMessageAndAState )
{
    const auto dir = freshDir( "blowup" );
    RunOptions o;
    o.quiet = true;
    Config c = smallRun( dir );
    // Inside the cloud: the initial state trips it, in the scan before the first snapshot is written.
    c.set( "safety.max_distance_m=150" );
    const std::string msg = test::errorOf<RunError>( [&] { runSimulation( c, o ); } );
    EXPECT_NE( msg.find( "safety.max_distance_m" ), std::string::npos ) << msg;
    EXPECT_NE( msg.find( "failed_0000000000.h5" ), std::string::npos ) << msg;
    EXPECT_TRUE( fs::exists( dir + "/failed_0000000000.h5" ) );
    EXPECT_TRUE( readSnapshot( dir + "/failed_0000000000.h5", true ).is_checkpoint );
}

TEST( Run, ABlowUpMidRunStopsWithinTheScanInterval )
{
    // A cloud spun far past break-up flies apart: its spheres cross the distance bound a few steps
    // in. The state scan runs every RunHealth::kScanSteps steps (and before every file), so the run
    // stops at the first scan after the crossing, with that state in the dump.
    const auto dir = freshDir( "blowup_mid_run" );
    RunOptions o;
    o.quiet = true;
    Config c = smallRun( dir );
    c.set( "gravity.method=\"none\"" );
    c.set( "initial.spin_period_h=0.1" ); // 3.5 m/s at the cloud's 200 m edge
    c.set( "safety.max_distance_m=230" );
    const std::string msg = test::errorOf<RunError>( [&] { runSimulation( c, o ); } );
    ASSERT_NE( msg.find( "safety.max_distance_m" ), std::string::npos ) << msg;
    const auto beyond = [&]( const std::string& file ) // the farthest sphere from the centre of mass
    {
        const HostState s = readSnapshot( file ).particles;
        const Kokkos::DefaultHostExecutionSpace host;
        return checkHealth( host, s, computeMoments( host, s ).centreOfMass() ).max_distance;
    };
    const std::string dump = stepName( dir, "failed", RunHealth::kScanSteps );
    ASSERT_TRUE( fs::exists( dump ) ) << msg;
    EXPECT_GT( beyond( dump ), 230.0 );
    EXPECT_LT( beyond( dir + "/snap_0000000000.h5" ), 230.0 );
}

TEST( Run, OverlapBeyondTheLimitStopsWithAMessageAndAState )
{
    const auto dir = freshDir( "overlap" );
    RunOptions o;
    o.quiet = true;
    Config c = pileRun( dir );
    c.set( "contact.k_n_N_m=2e4" ); // far too soft for 13 m/s impacts
    c.set( "run.dt_s=1e-3" );
    c.set( "contact.overlap_stop_fraction=0.05" );
    const std::string msg = test::errorOf<RunError>( [&] { runSimulation( c, o ); } );
    EXPECT_NE( msg.find( "contact.overlap_stop_fraction" ), std::string::npos ) << msg;
    EXPECT_NE( msg.find( "failed_" ), std::string::npos ) << msg;
}

TEST( Run, ABadParticleFileIsRefusedWithTheParticleNamed )
{
    // Issue 15 items 3 and 12: radius or mass <= 0, non-finite fields, duplicate ids and coincident
    // centres in initial.file are refused at load, naming the file, the particle and the value
    // (radius 0 used to abort with an uncaught std::invalid_argument; the others stopped the run a
    // step later, blaming run.dt_s).
    const auto dir = freshDir( "bad_particles" );
    RunOptions o;
    o.quiet = true;
    o.overwrite = true;
    auto configFor = [&]( const std::function<void( HostState& )>& spoil )
    {
        HostState h( 4 );
        for ( Index i = 0; i < 4; ++i )
        {
            h.x( i, 0 ) = 3.0 * i;
            h.radius( i ) = 1.0;
            h.mass( i ) = 10.0;
            h.inertia( i ) = 4.0;
            h.id( i ) = 7 + i;
        }
        spoil( h );
        const std::string file = dir + "/particles.h5";
        writeSnapshot( file, h, RunMetadata{} );
        Config c;
        c.set( "initial.kind=file" );
        c.set( "initial.file=" + file );
        c.set( "run.t_end_s=1" );
        c.set( "run.dt_s=0.1" );
        c.set( "output.dir=" + dir + "/run" );
        return c;
    };
    auto attempt = [&]( const std::function<void( HostState& )>& spoil )
    { return test::errorOf( [&] { runSimulation( configFor( spoil ), o ); } ); };
    EXPECT_NO_THROW( runSimulation( configFor( []( HostState& ) {} ), o ) ); // the good file runs
    std::string e = attempt( []( HostState& h ) { h.radius( 2 ) = 0.0; } );
    EXPECT_NE( e.find( "particles.h5': particle 2 (id 9) has radius 0" ), std::string::npos ) << e;
    e = attempt( []( HostState& h ) { h.mass( 1 ) = 0.0; } );
    EXPECT_NE( e.find( "particle 1 (id 8) has mass 0" ), std::string::npos ) << e;
    e = attempt( []( HostState& h ) { h.v( 3, 1 ) = NAN; } );
    EXPECT_NE( e.find( "particle 3 (id 10) has a non-finite" ), std::string::npos ) << e;
    e = attempt( []( HostState& h ) { h.id( 3 ) = 7; } );
    EXPECT_NE( e.find( "same id as particle" ), std::string::npos ) << e;
    e = attempt( []( HostState& h ) { h.x( 1, 0 ) = 0.0; } );
    EXPECT_NE( e.find( "same position as particle" ), std::string::npos ) << e;
}

TEST( Run, GravityRefreshInSecondsIsWholeStepsOfTheTimeStep )
{
    // gravity.refresh_s = 23 s at dt = 5 s is every floor(23 / 5) = 4 steps: the same bits as
    // gravity.refresh_steps = 4, also across a restart between refreshes (the kept field is restored
    // only if the refresh is known before the checkpoint is read); every step is another trajectory.
    RunOptions o;
    o.quiet = true;
    auto finalParticles = [&]( const std::string& name, const std::string& key, bool split )
    {
        const auto dir = freshDir( name );
        Config c = smallRun( dir );
        c.set( key );
        if ( split )
        {
            Config first = c;
            first.set( "run.max_steps=45" ); // steps 46 and 47 use the field kept from step 44
            runSimulation( first, o );
            RunOptions resume = o;
            resume.resume_latest = true;
            runSimulation( c, resume );
        }
        else
            runSimulation( c, o );
        return readSnapshot( dir + "/snap_0000000080.h5" ).particles;
    };
    const HostState steps4 = finalParticles( "refresh_steps4", "gravity.refresh_steps=4", false );
    expectSameParticles( finalParticles( "refresh_s23", "gravity.refresh_s=23", false ), steps4 );
    expectSameParticles( finalParticles( "refresh_s23_split", "gravity.refresh_s=23", true ), steps4 );
    const HostState every = finalParticles( "refresh_s1", "gravity.refresh_s=1", false ); // floor < 1: every step
    bool differs = false;
    for ( Index i = 0; i < every.numOwned() && !differs; ++i )
        differs = every.x( i, 0 ) != steps4.x( i, 0 );
    EXPECT_TRUE( differs );
}

TEST( Run, ARestartTakesAGivenTimeStepElseTheCheckpoints )
{
    // The time-step check of a hold (docs/spinup.md, "Convergence") branches a checkpoint with
    // another dt: an explicit run.dt_s wins over the checkpoint's; without it the checkpoint's stays.
    const auto dir = freshDir( "restart_dt" );
    RunOptions o;
    o.quiet = true;
    Config c = smallRun( dir ); // dt 5 s, t_end 400 s, checkpoint every 200 s
    c.set( "run.max_steps=40" );
    runSimulation( c, o );
    RunOptions resume = o;
    resume.resume_latest = true;
    Config half = smallRun( dir );
    half.set( "run.dt_s=2.5" );
    const RunSummary s = runSimulation( half, resume );
    EXPECT_EQ( s.steps, 80u ); // (400 - 200) / 2.5
    EXPECT_DOUBLE_EQ( s.final_time_s, 400.0 );
}

TEST( Run, OneWriterPerOutputFolderAndNoStaleLock )
{
    // Issue 15 item 7: two runs into one folder interleaved their files. The folder is locked for
    // the run's life; a lock held by a process that was killed -9 is gone with it.
    const auto dir = freshDir( "locked" );
    RunOptions o;
    o.quiet = true;
    Config c = smallRun( dir );
    c.set( "run.max_steps=2" );
    {
        const FolderLock other( dir, "another rubble run" );
        const std::string e = test::errorOf( [&] { runSimulation( c, o ); } );
        EXPECT_NE( e.find( "is in use by another rubble process (another rubble run, pid " ), std::string::npos ) << e;
    }
    const pid_t child = fork();
    if ( child == 0 )
    {
        const FolderLock mine( dir, "killed" );
        ::kill( ::getpid(), SIGKILL );
        _exit( 0 );
    }
    int status = 0;
    ASSERT_EQ( waitpid( child, &status, 0 ), child );
    ASSERT_TRUE( WIFSIGNALED( status ) );
    EXPECT_NO_THROW( runSimulation( c, o ) ); // the dead holder's lock is not stale
}

TEST( Run, ResumeFallsBackToTheOlderCheckpointWhenTheNewestIsDamaged )
{
    // Issue 15 item 13: a damaged newest checkpoint made --resume refuse without saying that the
    // older one was intact. Now it resumes from the newest readable one and says so; the run then
    // ends with the same bits as an uninterrupted one.
    const auto straight = freshDir( "fallback_straight" ), dir = freshDir( "fallback" );
    RunOptions o;
    o.quiet = true;
    const RunSummary full = runSimulation( smallRun( straight ), o );
    Config first = smallRun( dir );
    first.set( "run.max_steps=70" ); // checkpoints at t = 200 s and at the stop, t = 350 s
    const RunSummary part = runSimulation( first, o );
    ASSERT_EQ( latestCheckpoint( dir ), part.last_checkpoint );
    {
        std::ofstream damage( part.last_checkpoint, std::ios::binary | std::ios::trunc );
        damage << "not an HDF5 file any more";
    }
    RunOptions resume = o;
    resume.resume_latest = true;
    const RunSummary rest = runSimulation( smallRun( dir ), resume );
    EXPECT_EQ( rest.final_step, full.final_step );
    EXPECT_EQ( rest.steps, full.final_step - 40u ); // from the checkpoint at step 40 (t = 200 s)
    expectSameParticles( readSnapshot( full.last_snapshot ).particles, readSnapshot( rest.last_snapshot ).particles );
}
