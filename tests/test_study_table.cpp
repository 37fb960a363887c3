// The study's tables without running jobs: kappa against Eq. 22, the notes a row carries (T_c3 below
// T_c2, a model too coarse, a case spun past the fit period, what a --case run leaves unwritten)
// and the failure mode as the first event of the spin-up.
#include "TestHelpers.hpp"

#include "core/Error.hpp"
#include "core/Units.hpp"
#include "core/app/run/GranularDiagnostics.hpp"
#include "core/app/run/SpinPath.hpp"
#include "core/app/study/StudyFile.hpp"
#include "core/app/study/StudyPlan.hpp"
#include "core/app/study/StudyTable.hpp"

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
// A study whose tables are only formatted (writeStudyTables(..., false)), and a finished case of it.
StudySpec tableStudy( const std::string& scratch )
{
    StudySpec spec;
    spec.name = "t";
    spec.dir = test::freshDir( scratch );
    return spec;
}

CaseResult finishedCase( const std::string& name, double bulk_density )
{
    CaseResult r;
    r.name = name;
    r.spinup_done = r.complete = true;
    r.bulk_density = bulk_density;
    return r;
}
} // namespace

TEST( StudyTable, KappaOfAPeriodIsEq22 )
{
    // kappa = (2 pi / T) / sqrt(4 pi G rho / 3): T = 2.26 h -> 7.7227e-4 rad/s; rho = 2100 kg/m^3 ->
    // sqrt(5.8703e-7 s^-2) = 7.6618e-4 rad/s; kappa = 1.0079 (by hand).
    const double omega = 2 * units::pi / ( 2.26 * 3600 );
    EXPECT_NEAR( kappaOf( 2.26, 2100 ), omega / std::sqrt( 4 * units::pi * units::G * 2100 / 3 ), 1e-15 );
    EXPECT_NEAR( kappaOf( 2.26, 2100 ), 1.0079, 1e-4 );
    CaseResult r;
    r.spinup_done = true;
    r.tc3_status = "at most";
    r.tc3_h = 2.2;
    EXPECT_EQ( formatTc3( r ), "<= 2.2000" );
    r.tc3_status = "above";
    EXPECT_EQ( formatTc3( r ), "> 2.2000" );
}

TEST( StudyTable, SaysWhenTc3IsBelowTc2AndWhenAModelIsTooCoarse )
{
    // Issue 13: the paper searches from T_c2 up, so a T_c3 shorter than T_c2 must be marked, and a
    // model with too few internal particles or RVEs is flagged in the table and the CSV.
    const StudySpec spec = tableStudy( "study_table_notes" );
    CaseResult below = finishedCase( "A", 2100 );
    below.limits.c2.reached = true;
    below.limits.c2.period_h = 2.60;
    below.tc3_status = "found";
    below.tc3_h = 2.55;
    CaseResult above = below;
    above.name = "B";
    above.tc3_h = 2.65;
    above.resolution_warning = resolutionWarning( 1, 1 );
    const std::string md = writeStudyTables( spec, { below, above }, false );
    EXPECT_NE( md.find( "2.5500 (< T_c2)" ), std::string::npos ) << md;
    EXPECT_EQ( md.find( "2.6500 (< T_c2)" ), std::string::npos ) << md;
    EXPECT_NE( md.find( "'(< T_c2)' (A)" ), std::string::npos ) << md;
    EXPECT_NE( md.find( "(too coarse)" ), std::string::npos ) << md;
    EXPECT_NE( md.find( "'too coarse' (B): too coarse to mean anything: 1 internal" ), std::string::npos ) << md;
    EXPECT_EQ( formatTc3( above ), "2.6500" );
    // A --case run writes no files; it says how to write them (the materials study's --case run
    // printed its rows and left table.csv unwritten without a word).
    EXPECT_NE( md.find( "--tabulate` (with the same --dir and --set) writes them" ), std::string::npos ) << md;
    EXPECT_FALSE( std::filesystem::exists( std::filesystem::path( spec.dir ) / "table.csv" ) );
}

TEST( StudyTable, SaysWhichCasesWereSpunPastTheFitPeriod )
{
    // Issue 14: a dense case still intact at 2.26 h goes on along path 1's stages; the table says so.
    const StudySpec spec = tableStudy( "study_table_past" );
    CaseResult dense = finishedCase( "HCP-3000", 3000 );
    dense.failure_mode = "global disruption";
    dense.intact_to_period_h = 2.01;
    CaseResult light = dense;
    light.name = "HCP-1800";
    light.intact_to_period_h = 2.40;
    const std::string md = writeStudyTables( spec, { dense, light }, false );
    EXPECT_NE( md.find( "| global disruption (past 2.26 h) |" ), std::string::npos ) << md;
    EXPECT_NE( md.find( "'past 2.26 h' (HCP-3000): still intact at 2.26 h" ), std::string::npos ) << md;
    EXPECT_EQ( md.find( "(HCP-1800): still intact" ), std::string::npos ) << md;
}

// The failure mode is the first event of the spin-up; a pile that breaks globally before it sheds or
// dilates by T_c2's 0.001 is a global disruption, not "none" (the ~5k HCP ladder pile: disrupted at
// 2.383 h with eta_B within 0.001 of its reference).
TEST( StudyTable, FailureModeIsTheFirstEventOfTheSpinUp )
{
    EXPECT_EQ( firstFailureMode( NAN, NAN, NAN ), "none" );
    EXPECT_EQ( firstFailureMode( NAN, NAN, 2.0e5 ), "global disruption" );
    EXPECT_EQ( firstFailureMode( 1.0e5, 2.0e5, 3.0e5 ), "surface shedding" );
    EXPECT_EQ( firstFailureMode( 2.0e5, 1.0e5, 3.0e5 ), "interior dilation" );
    EXPECT_EQ( firstFailureMode( 3.0e5, 1.0e5, NAN ), "interior dilation" );
    EXPECT_EQ( firstFailureMode( NAN, 3.0e5, 2.0e5 ), "global disruption" );
    EXPECT_EQ( firstFailureMode( 2.0e5, NAN, 2.0e5 ), "surface shedding" ); // shedding as it disrupts
    EXPECT_EQ( firstFailureMode( NAN, 2.0e5, 2.0e5 ), "interior dilation" );
}

TEST( StudyTable, HoldsCsvCarriesEveryHoldsTrends )
{
    // holds.csv gives each hold's length and the creep test's trends beside the verdict, so that a stable
    // hold shows its margin to the floors (issue 14: a T_c3 that moves with the hold length).
    const StudySpec spec = tableStudy( "study_table_trends" );
    CaseResult r = finishedCase( "A", 2100 );
    HoldResult h;
    h.mark_h = 2.43;
    h.branch_time_s = 258527.0;
    h.hold_s = 59927.0;
    h.reason = "no significant trend";
    h.verdict.eta_b.change = -1.4e-4;
    h.verdict.eta_b.t = -3.2;
    h.verdict.theta_max.change = 0.25;
    h.verdict.coordination.change = -0.0259;
    h.lift_off_s = 56700.0;
    r.holds.push_back( h );
    writeStudyTables( spec, { r }, true );
    std::ifstream in( std::filesystem::path( spec.dir ) / "holds.csv" );
    std::string header, row;
    std::getline( in, header );
    std::getline( in, row );
    EXPECT_EQ( header, "case,period_h,branch_time_s,verdict,reason,hold_s,theta_max_change_deg,theta_max_t,"
                       "eta_b_change,eta_b_t,coordination_change,coordination_t,lift_off_s" );
    EXPECT_EQ( row, "A,2.4300,258527,stable,no significant trend,59927,0.25,0,-0.00014,-3.2,-0.0259,0,56700" );
}
