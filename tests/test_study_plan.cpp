// `rubble study` pieces without running jobs: the T_c3 search rounds on monotone and non-monotone
// verdicts, the study file's checks and messages, the job graph. (The tables: test_study_table.cpp.)
#include "TestHelpers.hpp"

#include "core/Error.hpp"
#include "core/Hdf5File.hpp"
#include "core/Units.hpp"
#include "core/app/run/GranularDiagnostics.hpp"
#include "core/app/run/JobFolder.hpp"
#include "core/app/run/SpinPath.hpp"
#include "core/app/study/StudyFile.hpp"
#include "core/app/study/StudyPlan.hpp"
#include "core/app/study/StudyTable.hpp"
#include "core/app/study/Tc3Checks.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

using namespace rubble;

namespace
{
// Runs the search against a stability oracle (creeping below index `first_stable`, as a trend of the
// creep test or, with `below`, as a disruption) and returns the decided boundary (first stable index;
// K when none) and the number of holds it took. `outlier` >= 0: that mark creeps too (a false alarm
// above the boundary, stable on both sides).
std::pair<int, int> search( int K, int first_stable, int start, int width, int below = kCreeping, int outlier = -1 )
{
    std::vector<int> verdict( K, -1 );
    int holds = 0;
    for ( int round = 0; round < 100; ++round )
    {
        const auto r = nextSearchRound( verdict, start, width );
        if ( r.empty() )
            break;
        EXPECT_LE( int( r.size() ), std::max( width, 1 ) );
        for ( int i : r )
        {
            EXPECT_EQ( verdict[i], -1 ) << "a mark is held twice";
            verdict[i] = i == outlier ? kCreeping : i >= first_stable ? kStable : below;
            ++holds;
        }
    }
    int hi = K;
    for ( int k = 0; k < K; ++k )
        if ( verdict[k] == 0 )
        {
            hi = k;
            break;
        }
    // Decided means: the boundary is bracketed by known verdicts, a trend confirmed one mark shorter.
    if ( hi < K && hi > 0 )
    {
        EXPECT_GE( verdict[hi - 1], kCreeping );
        EXPECT_TRUE( creepConfirmed( verdict, hi - 1 ) );
    }
    return { hi, holds };
}

// Runs the search as the study runner does: up to `slots` holds at a time, the plan read again after
// every finished hold (replaySearch over the marks finished so far), the hold that finishes next the
// first started or, with `last_first`, the last started. Returns the marks held, in index order.
std::vector<int> heldMarks( int K, int first_stable, int start, int width, int slots, bool last_first )
{
    std::vector<int> known( K, -1 ), running, held;
    for ( int guard = 0; guard < 10 * K; ++guard )
    {
        for ( int idx : replaySearch( known, start, width ).pending )
            if ( int( running.size() ) < slots && std::find( running.begin(), running.end(), idx ) == running.end() )
                running.push_back( idx );
        if ( running.empty() )
            break;
        const int done = last_first ? running.back() : running.front();
        running.erase( std::find( running.begin(), running.end(), done ) );
        EXPECT_EQ( known[done], -1 ) << "mark " << done << " held twice";
        known[done] = done >= first_stable ? kStable : kCreeping;
        held.push_back( done );
    }
    std::sort( held.begin(), held.end() );
    return held;
}

std::string writeFile( const std::string& dir, const std::string& name, const std::string& text )
{
    const std::string p = dir + "/" + name;
    std::ofstream( p ) << text;
    return p;
}

} // namespace

TEST( StudySearch, FindsEveryBoundaryWithLogarithmicHolds )
{
    const int K = 40; // e.g. 2.20 .. 2.59 h at 0.01 h
    for ( int width : { 1, 2, 3 } )
        for ( int start : { 0, 7, 20, 39 } )
            for ( int b = 0; b <= K; ++b )
                for ( int below : { int( kCreeping ), int( kDisrupted ) } )
                {
                    const auto [hi, holds] = search( K, b, start, width, below );
                    EXPECT_EQ( hi, b ) << "width " << width << " start " << start;
                    // Gallop then bisection: at most 2 (1 + ceil(log2(K + 1))) holds per slot of a
                    // round, and one to confirm a trend.
                    EXPECT_LE( holds, width * 2 * ( 1 + int( std::ceil( std::log2( K + 1.0 ) ) ) ) + 1 );
                }
    // Next to the start (T_c3 within a mark of T_c2, as in most rows) two holds decide it when the
    // creeping one disrupts, three when it creeps by a trend (confirmed one mark shorter); a
    // bisection of the whole window took 6-7 (table3-small's PP1: creeping at T_c2's mark 2.33 h, 8
    // stable holds from 2.34 to 2.92 h before the bracket closed).
    EXPECT_EQ( search( K, 21, 20, 1, kDisrupted ).second, 2 ); // creeping at the start, stable one mark above
    EXPECT_EQ( search( K, 20, 20, 1, kDisrupted ).second, 2 ); // stable at the start, creeping one mark below
    EXPECT_EQ( search( K, 21, 20, 1 ).second, 3 );             // the same, the creep confirmed at 19
    EXPECT_EQ( search( K, 20, 20, 1 ).second, 3 );             // ... at 18
    EXPECT_EQ( search( K, 24, 20, 1 ).second, 5 );            // four marks above: 20, 21, 22, 24, then 23 (22 confirms)
    EXPECT_EQ( search( 94, 8, 7, 1, kDisrupted ).second, 2 ); // PP1 on the 2.26-3.20 h window (bisection: 9)
    EXPECT_EQ( search( 94, 15, 17, 1 ).second, 5 );           // RCP: T_c3 two marks below T_c2's (bisection: 5)
}

// One hold that creeps by a trend with stable marks on both sides (table4-density-small's PP2 at
// 1800 kg/m^3: stable at T_c2's mark 2.72 h, creeping at 2.71 h, stable at 2.70 h) is not the
// boundary: the confirmation finds the stable mark below it and the search goes on to the real one.
TEST( StudySearch, AFalseAlarmNextToTheStartIsNotTheBoundary )
{
    const int K = 40;
    for ( int width : { 1, 2, 3 } )
        for ( int b : { 0, 5, 12, 20 } )
        {
            const auto [hi, holds] = search( K, b, 26, width, kCreeping, 25 );
            EXPECT_EQ( hi, b ) << "width " << width << " boundary " << b;
        }
    // A trend confirmed one mark shorter is the boundary even with stable marks further below.
    std::vector<int> v( 10, kUnheld );
    v[7] = kStable;
    v[6] = kCreeping;
    EXPECT_EQ( nextSearchRound( v, 7, 1 ), std::vector<int>{ 5 } );
    v[5] = kCreeping;
    EXPECT_TRUE( nextSearchRound( v, 7, 1 ).empty() );
    v[5] = kStable; // (had it been stable: 5 is the shortest stable mark, and the search goes on below it)
    EXPECT_EQ( searchBracket( v ).hi, 5 );
    EXPECT_EQ( nextSearchRound( v, 7, 1 ), std::vector<int>{ 3 } ); // the gallop from the start: 7 - 4
}

// nextSearchRound alone, given verdicts that no round of its own made: they count where they lie,
// the start is held first when it is open, and a closed bracket needs no more holds. (A study
// passes it only its replayed rounds' verdicts: replaySearch, MarksHeldDoNotDependOn... below.)
TEST( StudySearch, VerdictsFromAnotherSearchAreUsedWhereTheyLie )
{
    std::vector<int> v( 30, -1 );
    v[5] = 1;
    EXPECT_EQ( nextSearchRound( v, 9, 1 ), std::vector<int>{ 9 } );
    v[9] = 0;
    EXPECT_EQ( nextSearchRound( v, 9, 1 ), std::vector<int>{ 7 } ); // bisection of (5, 9)
    v[6] = 1;
    v[7] = 0;
    EXPECT_TRUE( nextSearchRound( v, 9, 1 ).empty() ); // 6 creeps, 7 stable: decided
}

TEST( StudySearch, NonMonotoneVerdictsStillTerminate )
{
    // Stable at 10, creeping at 12 (above it): the shortest stable mark with a creeping one just below.
    std::vector<int> v( 20, -1 );
    v[10] = 0;
    v[12] = 1;
    v[9] = 1;
    EXPECT_EQ( nextSearchRound( v, 0, 1 ), std::vector<int>{ 8 } ); // the trend at 9 confirmed at 8
    v[8] = 1;
    EXPECT_TRUE( nextSearchRound( v, 0, 1 ).empty() );
    EXPECT_EQ( nextSearchRound( std::vector<int>( 5, -1 ), 9, 1 ), std::vector<int>{ 4 } ); // start clamped
    EXPECT_TRUE( nextSearchRound( {}, 0, 1 ).empty() );
}

TEST( StudyFile, ParsesCasesAndAppliesSetsInOrder )
{
    const std::string dir = rubble::test::freshDir( "study_file" );
    writeFile( dir, "base.toml", "[spin]\nenabled = true\nperiod_final_h = 2.0\n[run]\nt_end_s = 100.0\n" );
    const std::string text = "[study]\nbase = \"base.toml\"\nparallel_jobs = 3\nset = [\"run.t_end_s=200\"]\n"
                             "[[case]]\nname = \"a\"\n[[case]]\nname = \"b\"\nconfiguration = \"PP1\"\n"
                             "set = [\"run.t_end_s=300\", \"spin.period_final_h=2.1\"]\n";
    const StudySpec s = parseStudy( text, dir + "/s.toml", dir );
    ASSERT_EQ( s.cases.size(), 2u );
    EXPECT_EQ( s.name, "s" );
    EXPECT_EQ( s.parallel_jobs, 3 );
    EXPECT_FALSE( s.creep_eta_events ); // the default
    StudyOverrides events;
    events.sets = { "study.creep_eta_events=true" };
    EXPECT_TRUE( parseStudy( text, dir + "/s.toml", dir, events ).creep_eta_events );
    EXPECT_EQ( s.cases[0].configuration, "a" );
    EXPECT_EQ( s.cases[1].configuration, "PP1" );
    EXPECT_DOUBLE_EQ( caseConfig( s, s.cases[0] ).getFloat( "run.t_end_s" ), 200.0 );
    const Config b = caseConfig( s, s.cases[1] );
    EXPECT_DOUBLE_EQ( b.getFloat( "run.t_end_s" ), 300.0 );
    EXPECT_DOUBLE_EQ( b.getFloat( "spin.period_final_h" ), 2.1 );
}

TEST( StudyFile, BuildFileKeysApplyBeforeTheCaseSets )
{
    const std::string dir = rubble::test::freshDir( "study_file_build" );
    writeFile( dir, "base.toml", "[spin]\nenabled = true\n[initial]\nkind = \"build\"\n" );
    writeFile( dir, "b.toml",
               "[build]\nname = \"PP1\"\nradius_min_m = 4.0\nradius_max_m = 32.0\noutput = \"elsewhere.h5\"\n" );
    const StudySpec s = parseStudy( "[study]\nbase = \"base.toml\"\n[[case]]\nname = \"a\"\nbuild_file = "
                                    "\"b.toml\"\nset = [\"build.radius_max_m=20\"]\n",
                                    dir + "/s.toml", dir );
    const Config c = caseConfig( s, s.cases[0] );
    EXPECT_EQ( c.getString( "build.name" ), "PP1" );
    EXPECT_DOUBLE_EQ( c.getFloat( "build.radius_min_m" ), 4.0 );
    EXPECT_DOUBLE_EQ( c.getFloat( "build.radius_max_m" ), 20.0 );                     // the case's set wins
    EXPECT_EQ( c.getString( "build.output" ), Config().getString( "build.output" ) ); // the study sets it
}

TEST( StudyPlan, AFinishedRunWithAnotherConfigurationIsRefused )
{
    // A finished spin-up is never rerun, so its results must belong to the configuration the study
    // file gives now; after an edit (here the run length) the study stops and names the folder.
    const std::string dir = rubble::test::freshDir( "study_changed" );
    writeFile( dir, "base.toml", "[spin]\nenabled = true\n[run]\nt_end_s = 100.0\n" );
    auto spec = [&]( const char* t_end )
    {
        return parseStudy( std::string( "[study]\nbase = \"base.toml\"\ndir = \"" ) + dir +
                               "/out\"\n[[case]]\nname = \"a\"\nset = [\"run.t_end_s=" + t_end + "\"]\n",
                           dir + "/s.toml", dir );
    };
    StudyPlan before( spec( "200" ) );
    before.refresh();
    ASSERT_EQ( before.ready().size(), 1u );
    const StudyJob spin = before.ready()[0];
    ASSERT_EQ( spin.kind, JobKind::SpinUp );
    prepareJob( spin );
    markJobDone( spin ); // as if it had run
    EXPECT_TRUE( jobFinished( spin ) );
    StudyPlan after( spec( "300" ) );
    try
    {
        after.refresh();
        FAIL() << "a finished job with another configuration was accepted";
    }
    catch ( const InputError& e )
    {
        const std::string msg = e.what();
        EXPECT_NE( msg.find( "a/spinup" ), std::string::npos ) << msg;
        EXPECT_NE( msg.find( "another configuration" ), std::string::npos ) << msg;
        EXPECT_NE( msg.find( "remove that folder" ), std::string::npos ) << msg;
        // What changed, and how to go on as it ran.
        EXPECT_NE( msg.find( "run.t_end_s = 200.0 -> 300.0" ), std::string::npos ) << msg;
        EXPECT_NE( msg.find( "--set run.t_end_s=200.0" ), std::string::npos ) << msg;
    }
    // A key at its default on one side is named as such.
    const auto d = jobConfigDifferences( "[contact]\nmu_s = 0.5\n", "[contact]\n" );
    ASSERT_EQ( d.size(), 1u );
    EXPECT_EQ( d[0].text(), "contact.mu_s = 0.5 -> 1.0 (default)" );
    EXPECT_TRUE( jobConfigDifferences( "[contact]\nmu_s = 1.0\n", "[contact]\n" ).empty() );
}

TEST( StudyPlan, AKeyTheSchemaGainedSinceAJobRanDoesNotOrphanIt )
{
    // A job.toml written before the schema had a key (here run.step_budget, removed from it) is
    // the same configuration when the key now has its default; a real change is still refused.
    const std::string dir = rubble::test::freshDir( "study_new_key" );
    writeFile( dir, "base.toml", "[spin]\nenabled = true\n[run]\nt_end_s = 100.0\n" );
    auto spec = [&]( const std::string& set )
    {
        return parseStudy( std::string( "[study]\nbase = \"base.toml\"\ndir = \"" ) + dir +
                               "/out\"\n[[case]]\nname = \"a\"\nset = [" + set + "]\n",
                           dir + "/s.toml", dir );
    };
    StudyPlan before( spec( "" ) );
    before.refresh();
    ASSERT_EQ( before.ready().size(), 1u );
    StudyJob old = before.ready()[0];
    std::istringstream in( old.config_toml );
    std::string kept;
    for ( std::string line; std::getline( in, line ); )
        if ( line.rfind( "step_budget", 0 ) != 0 )
            kept += line + "\n";
    ASSERT_NE( kept, old.config_toml );
    old.config_toml = kept;
    prepareJob( old );
    markJobDone( old );
    // (refresh() then reads the finished job's diagnostics, which this test does not write.)
    auto refusal = [&]( const std::string& set )
    {
        try
        {
            StudyPlan( spec( set ) ).refresh();
        }
        catch ( const std::exception& e )
        {
            return std::string( e.what() );
        }
        return std::string();
    };
    EXPECT_EQ( refusal( "" ).find( "another configuration" ), std::string::npos ) << refusal( "" );
    EXPECT_NE( refusal( "\"run.step_budget=5\"" ).find( "another configuration" ), std::string::npos );
}

TEST( StudyPlan, CasesSharingAPileWriteTheSameJob )
{
    // Two materials on one pile: either case may start or resume it, so its job.toml holds only what
    // decides the pile ([build], run.seed), not the case's contact or spin keys.
    const std::string dir = rubble::test::freshDir( "study_shared_pile" );
    writeFile( dir, "base.toml", "[spin]\nenabled = true\n[initial]\nkind = \"build\"\n[build]\npacking = \"hcp\"\n" );
    StudyPlan plan( parseStudy( "[study]\nbase = \"base.toml\"\ndir = \"" + dir +
                                    "/out\"\n[[case]]\nname = \"a\"\nset = [\"contact.mu_s=0.5\"]\n[[case]]\nname = "
                                    "\"b\"\nset = [\"contact.mu_s=1.3\", \"spin.period_final_h=2.3\"]\n",
                                dir + "/s.toml", dir ) );
    plan.refresh( { "a" } );
    ASSERT_EQ( plan.ready().size(), 1u );
    const StudyJob a = plan.ready()[0];
    plan.refresh( { "b" } );
    ASSERT_EQ( plan.ready().size(), 1u );
    const StudyJob b = plan.ready()[0];
    EXPECT_EQ( a.kind, JobKind::Pile );
    EXPECT_EQ( a.id, b.id );
    EXPECT_EQ( a.config_toml, b.config_toml );
    EXPECT_EQ( Config::fromString( a.config_toml, "pile" ).getString( "build.packing" ), "hcp" );
}

TEST( Tc3Search, MarksHeldDoNotDependOnWhichHoldFinishesFirst )
{
    // study_tiny_resume's holds.csv once differed under load: a round's second hold finishing first
    // sent the search to other marks (2.30 h instead of 2.35 h). Replayed by rounds, the marks are a
    // function of the verdicts alone: the same whichever hold of a round ends first, and with one
    // job slot as with one per hold of the round.
    for ( int K : { 12, 41 } )
        for ( int first_stable = 0; first_stable <= K; first_stable += 3 )
            for ( int start : { 0, K / 3, K - 2 } )
                for ( int width : { 2, 3 } )
                {
                    const auto a = heldMarks( K, first_stable, start, width, width, false );
                    EXPECT_EQ( a, heldMarks( K, first_stable, start, width, width, true ) )
                        << "K " << K << " boundary " << first_stable << " start " << start << " width " << width;
                    EXPECT_EQ( a, heldMarks( K, first_stable, start, width, 1, false ) )
                        << "one slot: K " << K << " boundary " << first_stable << " start " << start;
                    // And the search still decides the boundary.
                    int hi = K;
                    for ( int k : a )
                        if ( k >= first_stable )
                        {
                            hi = k;
                            break;
                        }
                    EXPECT_EQ( hi, first_stable == K ? K : std::max( first_stable, 0 ) )
                        << "K " << K << " boundary " << first_stable << " start " << start;
                }
}

TEST( StudyPlan, LongJobsStartFirst )
{
    // Holds of finished spin-ups wait while another case's spin-up (the long job) can start: the
    // density study ran its 40-minute spin-ups last, alone, when holds took the slots first.
    auto job = []( const char* id, JobKind k )
    {
        StudyJob j;
        j.id = id;
        j.kind = k;
        return j;
    };
    std::vector<StudyJob> jobs{ job( "a/hold_T2.3100h", JobKind::Hold ), job( "a/hold_T2.4100h", JobKind::Hold ),
                                job( "b/spinup", JobKind::SpinUp ), job( "c/spinup", JobKind::SpinUp ),
                                job( "piles/d", JobKind::Pile ) };
    orderReadyJobs( jobs );
    std::vector<std::string> ids;
    for ( const auto& j : jobs )
        ids.push_back( j.id );
    EXPECT_EQ(
        ids, ( std::vector<std::string>{ "piles/d", "b/spinup", "c/spinup", "a/hold_T2.3100h", "a/hold_T2.4100h" } ) );

    // study.order = "rows": case a's holds go before b's and c's spin-ups, so that a study stopped
    // early has a's row finished (a session that ends unannounced loses no half-done rows).
    orderReadyJobs( jobs, true );
    ids.clear();
    for ( const auto& j : jobs )
        ids.push_back( j.id );
    EXPECT_EQ(
        ids, ( std::vector<std::string>{ "piles/d", "a/hold_T2.3100h", "a/hold_T2.4100h", "b/spinup", "c/spinup" } ) );
}

TEST( StudyFile, OrderIsMakespanOrRows )
{
    const std::string dir = rubble::test::freshDir( "study_order_key" );
    writeFile( dir, "base.toml", "[spin]\nenabled = true\n" );
    auto parse = [&]( const std::string& extra )
    { return parseStudy( "[study]\nbase = \"base.toml\"\n" + extra + "[[case]]\nname = \"a\"\n", "s.toml", dir ); };
    EXPECT_FALSE( parse( "" ).rows_first );
    EXPECT_FALSE( parse( "order = \"makespan\"\n" ).rows_first );
    EXPECT_TRUE( parse( "order = \"rows\"\n" ).rows_first );
    // On the command line a bare word is a string, as in a run's --set; quoted works too.
    auto parseSet = [&]( const std::string& set )
    {
        return parseStudy( "[study]\nbase = \"base.toml\"\n[[case]]\nname = \"a\"\n", "s.toml", dir,
                           StudyOverrides{ { set }, "" } );
    };
    EXPECT_TRUE( parseSet( "study.order=rows" ).rows_first );
    EXPECT_TRUE( parseSet( "study.order=\"rows\"" ).rows_first );
    EXPECT_EQ( parseSet( "study.hold_s=5000" ).hold_s, 5000.0 ); // numbers stay numbers
    try
    {
        parse( "order = \"fastest\"\n" );
        FAIL() << "order = 'fastest' was accepted";
    }
    catch ( const InputError& e )
    {
        EXPECT_NE( std::string( e.what() ).find( "order = 'fastest'" ), std::string::npos ) << e.what();
        EXPECT_NE( std::string( e.what() ).find( "\"rows\"" ), std::string::npos ) << e.what();
    }
}

TEST( StudyPlan, DensityCasesScaleTheMassesOfOnePile )
{
    // Table 4: rho_B = 2100 M_a/M_P on one pile. Cases that set initial.bulk_density_kg_m3 share the
    // pile job (no rebuild per density), while build.bulk_density_kg_m3 builds another pile.
    const std::string dir = rubble::test::freshDir( "study_density_one_pile" );
    writeFile( dir, "base.toml", "[spin]\nenabled = true\n[initial]\nkind = \"build\"\n[build]\npacking = \"hcp\"\n" );
    StudyPlan plan( parseStudy( "[study]\nbase = \"base.toml\"\ndir = \"" + dir +
                                    "/out\"\n[[case]]\nname = \"a\"\nset = [\"initial.bulk_density_kg_m3=1800\"]\n"
                                    "[[case]]\nname = \"b\"\nset = [\"initial.bulk_density_kg_m3=3000\"]\n"
                                    "[[case]]\nname = \"c\"\nset = [\"build.bulk_density_kg_m3=3000\"]\n",
                                dir + "/s.toml", dir ) );
    std::vector<std::string> ids;
    for ( const char* name : { "a", "b", "c" } )
    {
        plan.refresh( { name } );
        ASSERT_EQ( plan.ready().size(), 1u ) << name;
        EXPECT_EQ( plan.ready()[0].kind, JobKind::Pile ) << name;
        ids.push_back( plan.ready()[0].id );
    }
    EXPECT_EQ( ids[0], ids[1] );
    EXPECT_NE( ids[0], ids[2] );
}

TEST( StudyFile, CommandLineSetsApplyToEveryCaseLast )
{
    const std::string dir = rubble::test::freshDir( "study_cli_sets" );
    writeFile( dir, "base.toml", "[spin]\nenabled = true\n" );
    StudySpec s = parseStudy( "[study]\nbase = \"base.toml\"\nset = [\"run.t_end_s=200\"]\n[[case]]\nname = \"a\"\n"
                              "[[case]]\nname = \"b\"\nset = [\"run.t_end_s=300\"]\n",
                              dir + "/s.toml", dir );
    s.command_line.sets = { "run.t_end_s=400", "build.bulk_density_kg_m3=1800" };
    for ( const auto& c : s.cases )
    {
        const Config cfg = caseConfig( s, c );
        EXPECT_DOUBLE_EQ( cfg.getFloat( "run.t_end_s" ), 400.0 ) << c.name; // over the study's and the case's
        EXPECT_DOUBLE_EQ( cfg.getFloat( "build.bulk_density_kg_m3" ), 1800.0 ) << c.name;
    }
    s.command_line.sets = { "run.t_end_s=-1" };
    try
    {
        caseConfig( s, s.cases[0] );
        FAIL() << "a negative run length was accepted";
    }
    catch ( const InputError& e )
    {
        EXPECT_NE( std::string( e.what() ).find( "--set \"run.t_end_s=-1\"" ), std::string::npos ) << e.what();
    }
}

TEST( StudyFile, CommandLineStudySetsReplaceStudyKeys )
{
    const std::string dir = rubble::test::freshDir( "study_cli_study_sets" );
    writeFile( dir, "base.toml", "[spin]\nenabled = true\n" );
    const std::string text = "[study]\nbase = \"base.toml\"\nhold_s = 500.0\n[[case]]\nname = \"a\"\n";
    const StudySpec s =
        parseStudy( text, dir + "/s.toml", dir,
                    StudyOverrides{ { "study.hold_s=900", "study.search_max_h=4.0", "study.name='x'" }, "" } );
    EXPECT_DOUBLE_EQ( s.hold_s, 900.0 );
    EXPECT_DOUBLE_EQ( s.search_max_h, 4.0 );
    EXPECT_EQ( s.name, "x" );
    const std::string unknown = rubble::test::errorOf(
        [&] {
            parseStudy( text, dir + "/s.toml", dir, StudyOverrides{ { "study.hold_x=1" }, "" } );
        } );
    EXPECT_NE( unknown.find( "--set study" ), std::string::npos ) << unknown;
    EXPECT_NE( unknown.find( "hold_x" ), std::string::npos ) << unknown;
    EXPECT_NE( unknown.find( "hold_s" ), std::string::npos ) << unknown; // the accepted keys
    const std::string bad = rubble::test::errorOf(
        [&] {
            parseStudy( text, dir + "/s.toml", dir, StudyOverrides{ { "study.hold_s=abc" }, "" } );
        } );
    EXPECT_NE( bad.find( "study.hold_s=abc" ), std::string::npos ) << bad;
}

// [configuration.<name>] gives every case of that configuration its build_file and sets, as if each
// case repeated them before its own; a case's own build_file and sets win.
TEST( StudyFile, ConfigurationTablesActAsIfEveryCaseRepeatedThem )
{
    const std::string dir = rubble::test::freshDir( "study_file_configuration" );
    writeFile( dir, "base.toml", "[spin]\nenabled = true\n[initial]\nkind = \"build\"\n" );
    writeFile( dir, "pp1.toml", "[build]\nname = \"PP1\"\nradius_min_m = 4.0\nradius_max_m = 32.0\n" );
    writeFile( dir, "other.toml", "[build]\nname = \"PP1\"\nradius_min_m = 6.0\n" );
    const std::string head = "[study]\nbase = \"base.toml\"\n";
    const StudySpec shared = parseStudy(
        head + "[configuration.PP1]\nbuild_file = \"pp1.toml\"\nset = [\"contact.overlap_target_fraction=0.00125\", "
               "\"run.t_end_s=300\"]\n"
               "[[case]]\nname = \"a\"\nconfiguration = \"PP1\"\nset = [\"initial.bulk_density_kg_m3=1800\"]\n"
               "[[case]]\nname = \"b\"\nconfiguration = \"PP1\"\nbuild_file = \"other.toml\"\nset = "
               "[\"run.t_end_s=400\"]\n"
               "[[case]]\nname = \"c\"\nconfiguration = \"HCP\"\n",
        dir + "/s.toml", dir );
    const StudySpec repeated = parseStudy(
        head + "[[case]]\nname = \"a\"\nconfiguration = \"PP1\"\nbuild_file = \"pp1.toml\"\n"
               "set = [\"contact.overlap_target_fraction=0.00125\", \"run.t_end_s=300\", "
               "\"initial.bulk_density_kg_m3=1800\"]\n"
               "[[case]]\nname = \"b\"\nconfiguration = \"PP1\"\nbuild_file = \"other.toml\"\n"
               "set = [\"contact.overlap_target_fraction=0.00125\", \"run.t_end_s=300\", \"run.t_end_s=400\"]\n"
               "[[case]]\nname = \"c\"\nconfiguration = \"HCP\"\n",
        dir + "/s.toml", dir );
    ASSERT_EQ( shared.cases.size(), 3u );
    for ( std::size_t i = 0; i < 3; ++i )
        EXPECT_EQ( caseConfig( shared, shared.cases[i] ).resolvedToml(),
                   caseConfig( repeated, repeated.cases[i] ).resolvedToml() )
            << shared.cases[i].name;
    const Config a = caseConfig( shared, shared.cases[0] ), b = caseConfig( shared, shared.cases[1] );
    EXPECT_DOUBLE_EQ( a.getFloat( "build.radius_max_m" ), 32.0 ); // the configuration's build file
    EXPECT_DOUBLE_EQ( a.getFloat( "run.t_end_s" ), 300.0 );
    EXPECT_DOUBLE_EQ( b.getFloat( "build.radius_min_m" ), 6.0 ); // the case's own build file wins
    EXPECT_DOUBLE_EQ( b.getFloat( "run.t_end_s" ), 400.0 );      // and its own set
    EXPECT_DOUBLE_EQ( b.getFloat( "contact.overlap_target_fraction" ), 0.00125 );
    EXPECT_FALSE( caseConfig( shared, shared.cases[2] ).isSet( "contact.overlap_target_fraction" ) );

    auto err = [&]( const std::string& text )
    { return rubble::test::errorOf( [&] { parseStudy( head + text, dir + "/s.toml", dir ); } ); };
    const std::string one = "[[case]]\nname = \"a\"\n";
    EXPECT_NE(
        err( "[configuration.a]\nsets = []\n" + one ).find( "s.toml:4: unknown key 'sets' in [configuration.a]" ),
        std::string::npos );
    EXPECT_NE( err( "[configuration.RCP]\nset = []\n" + one ).find( "[configuration.RCP] matches no case" ),
               std::string::npos );
    EXPECT_NE( err( "[configuration.a]\nbuild_file = \"nope.toml\"\n" + one ).find( "build_file = 'nope.toml'" ),
               std::string::npos );
    EXPECT_NE( err( "configuration = 3\n" + one ).find( "unknown key 'configuration' in [study]" ), std::string::npos );
    EXPECT_NE( err( "[configuration]\na = 3\n" + one ).find( "[configuration.a] must be a table" ), std::string::npos );
    const std::string bad = err( "[configuration.a]\nset = [\"spin.period_final=2\"]\n" + one );
    EXPECT_NE( bad.find( "[configuration.a] set (case 'a') \"spin.period_final=2\"" ), std::string::npos ) << bad;
    const std::string own =
        err( "[configuration.a]\nset = [\"spin.enabled=true\"]\n" + one + "set = [\"spin.period_final=2\"]\n" );
    EXPECT_NE( own.find( "case 'a' set \"spin.period_final=2\"" ), std::string::npos ) << own;
}

TEST( StudyFile, BadInputNamesTheFileKeyAndWhatIsAccepted )
{
    const std::string dir = rubble::test::freshDir( "study_file_bad" );
    writeFile( dir, "base.toml", "[spin]\nenabled = true\n" );
    writeFile( dir, "nospin.toml", "[run]\nt_end_s = 1.0\n" );
    auto err = [&]( const std::string& text )
    { return rubble::test::errorOf( [&] { parseStudy( text, dir + "/s.toml", dir ); } ); };
    const std::string head = "[study]\nbase = \"base.toml\"\n";
    EXPECT_NE(
        err( head + "hold = 5\n[[case]]\nname = \"a\"\n" ).find( "s.toml:3: unknown key 'hold' in [study]; accepted:" ),
        std::string::npos );
    EXPECT_NE( err( head + "[[case]]\nname = \"a b\"\n" ).find( "name = 'a b'" ), std::string::npos );
    EXPECT_NE( err( head + "[[case]]\nname = \"a\"\n[[case]]\nname = \"a\"\n" ).find( "used twice" ),
               std::string::npos );
    EXPECT_NE( err( head ).find( "at least one [[case]]" ), std::string::npos );
    EXPECT_NE( err( "[study]\nbase = \"missing.toml\"\n[[case]]\nname = \"a\"\n" ).find( "missing.toml" ),
               std::string::npos );
    EXPECT_NE( err( head + "hold_s = -3\n[[case]]\nname = \"a\"\n" ).find( "hold_s = -3" ), std::string::npos );
    // A bad override is caught when the study is read, with the case and the key named.
    const std::string e = err( head + "[[case]]\nname = \"a\"\nset = [\"spin.period_final=2\"]\n" );
    EXPECT_NE( e.find( "case 'a'" ), std::string::npos ) << e;
    EXPECT_NE( e.find( "spin.period_final_h" ), std::string::npos ) << e; // did you mean
    EXPECT_NE( err( "[study]\nbase = \"nospin.toml\"\n[[case]]\nname = \"a\"\n" ).find( "spin.enabled" ),
               std::string::npos );
    EXPECT_NE( err( head + "[cases]\n" ).find( "unknown table 'cases'" ), std::string::npos );
    // Convergence checks: the names accepted, each once.
    const std::string c = err( head + "convergence = [\"dt2\", \"kn2\"]\n[[case]]\nname = \"a\"\n" );
    EXPECT_NE( c.find( "convergence = [..., \"kn2\", ...]: unknown check; accepted: \"dt2\"" ), std::string::npos )
        << c;
    EXPECT_NE( err( head + "convergence = [\"an2\", \"an2\"]\n[[case]]\nname = \"a\"\n" ).find( "twice" ),
               std::string::npos );
    EXPECT_EQ( parseStudy( head + "convergence = [\"long\", \"dt2\"]\n[[case]]\nname = \"a\"\n", dir + "/s.toml", dir )
                   .convergence,
               ( std::vector<std::string>{ "long", "dt2" } ) );
}

TEST( Tc3Checks, EachCheckRefinesOneParameterOfTheSearchsHold )
{
    // The hold as the search ran it, from a branch checkpoint at t = 1000 s held 600 s.
    const std::string dir = rubble::test::freshDir( "tc3_checks" );
    const std::string branch = dir + "/branch.h5";
    {
        Hdf5File f( branch, Hdf5File::Mode::WriteAtomic );
        f.createGroup( "/header" );
        f.writeAttribute( "/header", "dt_s", 0.04 );
        f.commit();
    }
    const Config hold = Config::fromString(
        "[run]\nt_end_s = 1600.0\ndt_s = 0.0\n[analysis]\ninterval_s = 300.0\n[output]\ndiagnostics_interval_s = "
        "300.0\n[spin]\nenabled = true\nhold_from_s = 1000.0\n",
        "hold" );
    auto checked = [&]( const char* v )
    {
        Config c = hold;
        applyTc3Check( v, c, branch, 1000.0, 600.0 );
        return c;
    };
    // dt2: half the step the branch ran with (the spin-up chose it: run.dt_s = 0 in its configuration).
    EXPECT_EQ( checked( "dt2" ).getFloat( "run.dt_s" ), 0.02 );
    EXPECT_EQ( checked( "dt2" ).getFloat( "analysis.interval_s" ), 300.0 );
    EXPECT_EQ( checked( "an2" ).getFloat( "analysis.interval_s" ), 150.0 );
    // The analysis runs at the diagnostics rows only: theirs (300 s here) follows it down.
    EXPECT_EQ( checked( "an2" ).getFloat( "output.diagnostics_interval_s" ), 150.0 );
    EXPECT_EQ( checked( "long" ).getFloat( "output.diagnostics_interval_s" ), 300.0 );
    EXPECT_EQ( checked( "an2" ).getFloat( "run.t_end_s" ), 1600.0 );
    EXPECT_EQ( checked( "long" ).getFloat( "run.t_end_s" ), 1900.0 );
    EXPECT_EQ( checked( "long" ).getFloat( "run.dt_s" ), 0.0 );
    EXPECT_EQ( checked( "long2" ).getFloat( "run.t_end_s" ), 2200.0 );
    EXPECT_EQ( checked( "long2" ).getFloat( "analysis.interval_s" ), 300.0 );
    EXPECT_NE( rubble::test::errorOf( [&] { checked( "kn2" ); } )
                   .find( "'kn2': unknown; accepted: \"dt2\" (time step / 2), \"an2\"" ),
               std::string::npos );
    EXPECT_EQ( checkName( "dt2", 2.31 ), "check_dt2_T2.3100h" );
}

TEST( Tc3Checks, TheSummarySaysWhichWayTheBoundaryMoves )
{
    auto check = [&]( const char* v, double mark, bool search_creeping, bool creeping )
    {
        Tc3Check c;
        c.variant = v;
        c.mark_h = mark;
        c.search_creeping = search_creeping;
        c.done = true;
        c.result.creeping = creeping;
        return c;
    };
    // The search: stable at 2.32 h (T_c3), creeping at 2.31 h.
    std::vector<Tc3Check> same = { check( "dt2", 2.32, false, false ), check( "dt2", 2.31, true, true ),
                                   check( "long", 2.32, false, false ), check( "long", 2.31, true, true ) };
    EXPECT_EQ( tc3CheckSummary( same ), "dt2 long: same verdicts" );
    EXPECT_EQ( tc3CheckSummary( {} ), "" );
    std::vector<Tc3Check> moved = same;
    moved[1].result.creeping = false; // dt/2 holds the shorter mark: the boundary is lower
    moved[2].result.creeping = true;  // the longer hold creeps at T_c3: the boundary is higher
    EXPECT_EQ( tc3CheckSummary( moved ), "dt2: 2.3100 h stable (search: creeping): T_c3 <= 2.3100 h; "
                                         "long: 2.3200 h creeping (search: stable): T_c3 > 2.3200 h" );
    // Followed to the boundary (nextCheckMark): the long hold creeps at 2.33 h too and holds at 2.34 h.
    std::vector<Tc3Check> followed = moved;
    followed.push_back( check( "long", 2.33, false, true ) );
    followed.push_back( check( "long", 2.34, false, false ) );
    EXPECT_EQ( tc3CheckSummary( followed ),
               "dt2: 2.3100 h stable (search: creeping): T_c3 <= 2.3100 h; long: 2.3200 h creeping (search: stable), "
               "2.3300 h creeping (search: stable): T_c3 2.3400 h (search: 2.3200 h)" );
    // Both of one check's verdicts flip: not resolved (PPC at Delta t / 2: 2.36 h creeps, 2.35 h holds).
    std::vector<Tc3Check> both = same;
    both[0].result.creeping = true;
    both[1].result.creeping = false;
    EXPECT_EQ( tc3CheckSummary( both ), "long: same verdicts; dt2: 2.3100 h stable (search: creeping), 2.3200 h "
                                        "creeping (search: stable): T_c3 > 2.3200 h; a stable mark below a creeping "
                                        "one: not monotone" );
    moved[3].done = false;
    EXPECT_EQ( tc3CheckSummary( moved ), "running (3 of 4 done)" );
}

TEST( Tc3Checks, ACheckThatDisagreesFollowsTheBoundaryAMarkAtATime )
{
    // Marks 0..9 (2.30, 2.31, ... h); the search: creeping at 3, stable at 4 (T_c3).
    using V = std::map<int, int>;
    EXPECT_EQ( nextCheckMark( {}, 10, 6 ), -1 );
    // Creeping at T_c3 too (a longer hold): one mark up at a time until a stable one is held.
    EXPECT_EQ( nextCheckMark( V{ { 3, kCreeping }, { 4, kCreeping } }, 10, 6 ), 5 );
    EXPECT_EQ( nextCheckMark( V{ { 3, kCreeping }, { 4, kCreeping }, { 5, kDisrupted } }, 10, 6 ), 6 );
    EXPECT_EQ( nextCheckMark( V{ { 3, kCreeping }, { 4, kCreeping }, { 5, kStable } }, 10, 6 ), -1 );
    // Stable one mark shorter (a smaller step): down until a creeping one; not below the first mark.
    EXPECT_EQ( nextCheckMark( V{ { 3, kStable }, { 4, kStable } }, 10, 6 ), 2 );
    EXPECT_EQ( nextCheckMark( V{ { 2, kCreeping }, { 3, kStable }, { 4, kStable } }, 10, 6 ), -1 );
    EXPECT_EQ( nextCheckMark( V{ { 0, kStable }, { 1, kStable } }, 10, 6 ), -1 );
    // Not past the last mark, and no more than max_marks holds.
    EXPECT_EQ( nextCheckMark( V{ { 8, kCreeping }, { 9, kCreeping } }, 10, 6 ), -1 );
    EXPECT_EQ( nextCheckMark( V{ { 3, kCreeping }, { 4, kCreeping }, { 5, kCreeping } }, 10, 3 ), -1 );
    // Both decisive verdicts flipped: the creeping one at T_c3 is followed up.
    EXPECT_EQ( nextCheckMark( V{ { 3, kStable }, { 4, kCreeping } }, 10, 6 ), 5 );
}

// Issue 14: Table 4 as the paper designed it: all six configurations at >= 4 densities, one pile per
// configuration (masses scaled), and path 1 itself up to 2.26 h, then its own stages continued.
TEST( StudyFile, DensityStudiesScaleOnePilePerConfigurationAlongPath1Continued )
{
    SpinPath::ThreePhase p1; // Table 5, path 1, with the studies' 4000 s of settling
    p1.t_start_s = 4000.0;
    const SpinPath path1( p1 );
    const double end1 = path1.endOfSpinUp(); // 331,000 s: T = 2.26 h
    for ( const char* size : { "small", "paper" } )
    {
        const std::string file = std::string( RUBBLE_SOURCE_DIR ) + "/configs/studies/table4-density-" + size + ".toml";
        const std::string dir = rubble::test::freshDir( std::string( "study_density_design_" ) + size );
        const StudySpec spec = readStudyFile( file, StudyOverrides{ {}, dir } );
        std::map<std::string, std::set<double>> densities;
        std::map<std::string, std::set<std::string>> piles;
        StudyPlan plan( spec );
        for ( const auto& c : spec.cases )
        {
            const Config cfg = caseConfig( spec, c );
            const double rho = cfg.getFloat( "initial.bulk_density_kg_m3" );
            EXPECT_GT( rho, 0.0 ) << c.name << ": the masses are scaled, not the pile rebuilt";
            EXPECT_DOUBLE_EQ( cfg.getFloat( "build.bulk_density_kg_m3" ), 2100.0 ) << c.name;
            densities[c.configuration].insert( rho );
            plan.refresh( { c.name } );
            ASSERT_EQ( plan.ready().size(), 1u ) << c.name;
            ASSERT_EQ( plan.ready()[0].kind, JobKind::Pile ) << c.name;
            piles[c.configuration].insert( plan.ready()[0].id );

            const SpinPath path = SpinPath::fromConfig( cfg );
            for ( double t = 0; t <= end1; t += 250.0 )
                ASSERT_NEAR( path.periodHours( t ), path1.periodHours( t ), 1e-12 ) << c.name << " t = " << t;
            // Past 2.26 h: the same stage rate (mid-stage slopes) and rests, not a faster ramp.
            const double stage = 47500.0, rest = 7000.0, first = 11000.0 + stage / 2;
            const double rate1 = ( path1.periodHours( first + 1 ) - path1.periodHours( first - 1 ) ) / 2;
            for ( int k = 6; k < 9; ++k )
            {
                const double mid = 11000.0 + k * ( stage + rest ) + stage / 2;
                EXPECT_NEAR( ( path.periodHours( mid + 1 ) - path.periodHours( mid - 1 ) ) / 2, rate1, 1e-12 )
                    << c.name;
                const double in_rest = 11000.0 + k * ( stage + rest ) - rest / 2;
                EXPECT_NEAR( path.periodHours( in_rest + 1 ), path.periodHours( in_rest - 1 ), 1e-12 ) << c.name;
            }
            EXPECT_LT( path.periodHours( path.endOfSpinUp() ), 2.0 ) << c.name;
            EXPECT_LE( path.endOfSpinUp(), cfg.getFloat( "run.t_end_s" ) ) << c.name;
        }
        EXPECT_EQ( densities.size(), 6u ) << file;
        for ( const auto& [conf, rhos] : densities )
        {
            EXPECT_GE( rhos.size(), 4u ) << conf;
            EXPECT_EQ( piles[conf].size(), 1u ) << conf << ": one pile for all its densities";
        }
    }
}
