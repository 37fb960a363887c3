#include "StudyTable.hpp"

#include "analysis/ContinuumTheory.hpp"
#include "analysis/CriticalLimits.hpp"
#include "core/Hdf5File.hpp"
#include "core/Units.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

namespace fs = std::filesystem;

namespace rubble
{
namespace
{
std::string fmt( const char* f, double v )
{
    if ( !std::isfinite( v ) )
        return "";
    char buf[64];
    std::snprintf( buf, sizeof buf, f, v );
    return buf;
}

std::string limitText( const SpinLimit& l, bool done )
{
    if ( !done )
        return "...";
    return l.reached ? fmt( "%.4f", l.period_h ) : "not reached";
}

std::string csvField( const std::string& s )
{
    return s.find_first_of( ",\"" ) == std::string::npos ? s : "\"" + s + "\"";
}

// The columns holds.csv and checks.csv share after a hold's reason: its length, the creep test's
// trends and the lift-off (kHoldColumnsHeader names them; an unfinished check leaves them empty).
const std::string kHoldColumnsHeader = "hold_s," + creepTrendsCsvHeader() + ",lift_off_s";
std::string holdColumnsCsv( const HoldResult& h )
{
    return fmt( "%.6g", h.hold_s ) + "," + creepTrendsCsv( h.verdict ) + "," +
           ( std::isfinite( h.lift_off_s ) ? fmt( "%.0f", h.lift_off_s ) : std::string() );
}
std::string emptyHoldColumnsCsv()
{
    return std::string( std::count( kHoldColumnsHeader.begin(), kHoldColumnsHeader.end(), ',' ), ',' );
}
} // namespace

double omegaOfPeriod( double period_h ) { return 2.0 * units::pi / ( period_h * units::hour_s ); }

double kappaOf( double period_h, double rho )
{
    return omegaOfPeriod( period_h ) / std::sqrt( 4.0 * units::pi * units::G * rho / 3.0 );
}

// A stable hold at a shorter period than T_c2: the paper's search starts at T_c2 and goes up, so it
// could not report this; the table says so instead of hiding it (issue 13).
bool tc3BelowTc2( const CaseResult& r )
{
    return ( r.tc3_status == "found" || r.tc3_status == "at most" ) && r.limits.c2.reached &&
           r.tc3_h < r.limits.c2.period_h - 1e-9;
}

std::string formatTc3( const CaseResult& r )
{
    const std::string below = tc3BelowTc2( r ) ? " (< T_c2)" : "";
    if ( r.tc3_status == "found" )
        return fmt( "%.4f", r.tc3_h ) + below;
    if ( r.tc3_status == "at most" )
        return "<= " + fmt( "%.4f", r.tc3_h ) + below;
    if ( r.tc3_status == "above" )
        return "> " + fmt( "%.4f", r.tc3_h );
    return r.spinup_done ? r.tc3_status : "...";
}

namespace
{
// One row per case: the Markdown table's, table.csv's, and holds.csv's rows of its holds.
struct CaseRows
{
    std::string md, csv, holds, checks;
};

// Intact below the study's fit period (2.26 h, path 1's T_final): the spin-up went on past it.
bool spunPastFitPeriod( const StudySpec& spec, const CaseResult& r )
{
    return spec.fit_period_h > 0 && r.intact_to_period_h < spec.fit_period_h - 1e-6;
}

CaseRows caseRows( const StudySpec& spec, const std::vector<CaseResult>& results )
{
    CaseRows t;
    for ( const auto& r : results )
    {
        const bool done = r.spinup_done;
        const double k1 = r.limits.c1.reached ? kappaOf( r.limits.c1.period_h, r.bulk_density ) : NAN,
                     k2 = r.limits.c2.reached ? kappaOf( r.limits.c2.period_h, r.bulk_density ) : NAN,
                     k3 = r.tc3_status == "found" ? kappaOf( r.tc3_h, r.bulk_density ) : NAN;
        const std::string checks = tc3CheckSummary( r.checks );
        t.md += "| " + r.name + " | " + r.configuration + " | " + r.label + " | " +
                ( done ? std::to_string( r.n_particles ) : "..." ) + " | " + fmt( "%.0f", r.bulk_density ) + " | " +
                fmt( "%.4f", r.eta_b0 ) + " | " + fmt( "%.1f", r.phi_deg ) + " | " + limitText( r.limits.c1, done ) +
                " | " + limitText( r.limits.c2, done ) + " | " + formatTc3( r ) + " | " + fmt( "%.3f", k3 ) + " | " +
                ( done ? r.failure_mode : "..." ) +
                ( spunPastFitPeriod( spec, r ) ? " (past " + fmt( "%.4g", spec.fit_period_h ) + " h)" : "" ) +
                ( r.resolution_warning.empty() ? "" : " (too coarse)" ) + " | " + ( r.checks.empty() ? "-" : checks ) +
                " |\n";
        t.csv += csvField( r.name ) + "," + csvField( r.configuration ) + "," + csvField( r.label ) + "," +
                 ( done ? std::to_string( r.n_particles ) : "" ) + "," + fmt( "%.6g", r.bulk_density ) + "," +
                 fmt( "%.6f", r.eta_b0 ) + "," + fmt( "%.4f", r.phi_deg ) + "," +
                 ( r.limits.c1.reached ? fmt( "%.4f", r.limits.c1.period_h ) : "" ) + "," + r.limits.c1.quantity + "," +
                 ( r.limits.c2.reached ? fmt( "%.4f", r.limits.c2.period_h ) : "" ) + "," +
                 ( std::isfinite( r.tc3_h ) ? fmt( "%.4f", r.tc3_h ) : "" ) + "," + r.tc3_status + "," +
                 fmt( "%.6f", k1 ) + "," + fmt( "%.6f", k2 ) + "," + fmt( "%.6f", k3 ) + "," +
                 ( done ? r.failure_mode : "" ) + "," + fmt( "%.4f", r.shed_period_h ) + "," +
                 fmt( "%.6f", r.shed_fraction_end ) + "," + fmt( "%.4f", r.disruption_period_h ) + "," +
                 std::to_string( r.holds.size() ) + "," + csvField( r.resolution_warning ) + "," +
                 fmt( "%.4f", r.intact_to_period_h ) + "," + csvField( checks ) + "\n";
        for ( const auto& h : r.holds )
            t.holds += csvField( r.name ) + "," + fmt( "%.4f", h.mark_h ) + "," + fmt( "%.10g", h.branch_time_s ) +
                       "," + ( h.creeping ? "creeping" : "stable" ) + "," + csvField( h.reason ) + "," +
                       holdColumnsCsv( h ) + "\n";
        for ( const auto& k : r.checks )
            t.checks += csvField( r.name ) + "," + k.variant + "," + fmt( "%.4f", k.mark_h ) + "," +
                        ( k.search_creeping ? "creeping" : "stable" ) + "," +
                        ( k.done ? ( k.result.creeping ? "creeping" : "stable" ) : "running" ) + "," +
                        ( k.done ? ( k.agrees() ? "yes" : "no" ) : "" ) + "," + csvField( k.result.reason ) + "," +
                        ( k.done ? holdColumnsCsv( k.result ) : emptyHoldColumnsCsv() ) + "\n";
    }
    return t;
}

// What the table's columns mean, and a note for each case that needs one.
std::string tableNotes( const StudySpec& spec, const std::vector<CaseResult>& results )
{
    std::string md =
        "\nT_c1: first |d(b/a)| or |d(c/a)| > 0.01; T_c2: first |d eta_B| > 0.001; T_c3: shortest held period "
        "without creep, the creep one step shorter a disruption or confirmed by the next step (search step " +
        fmt( "%.4g", spec.search_step_h ) +
        " h; '<=' stable at the shortest candidate, '>' creeping at the longest); phi = max theta_max within one "
        "step of T_c3; kappa_3 = Omega_c3 / sqrt(4 pi G rho_B / 3). Failure mode: whichever came first in the "
        "spin-up, surface shedding (the main body lost >= max(1, N/1000) particles), interior dilation (T_c2) or a "
        "global disruption (the shape or packing broke with neither first).\n";
    if ( spec.creep_lift_off )
        md += "\nHolds judged with [study] creep_lift_off = true: a hold in which a sphere lifts off the surface (the "
              "farthest sphere 5% farther out than at the branch) creeps.\n";
    if ( spec.creep_eta_events )
        md += "\nHolds judged with [study] creep_eta_events = true: an eta_B fall carried by one event (a boulder's "
              "Voronoi cell changing) is not creep.\n";
    if ( !spec.convergence.empty() )
    {
        md += "\nT_c3 checks ([study] convergence): the stable hold at T_c3 and the creeping one a step shorter "
              "rerun from the same branch checkpoints with";
        for ( std::size_t k = 0; k < spec.convergence.size(); ++k )
            md += std::string( k ? "," : "" ) + " " + spec.convergence[k] + " = " +
                  tc3CheckMeaning( spec.convergence[k] );
        md += "; 'same verdicts': T_c3 has converged in that parameter to one search step; otherwise the check "
              "holds the next marks, one at a time (up to " +
              std::to_string( kMaxCheckMarks ) +
              " in all), until it has its own T_c3, given beside the search's (checks.csv: every check hold; "
              "at a mark the search did not hold, search_verdict is the one its bracket implies).\n";
    }
    for ( const auto& r : results )
        if ( tc3BelowTc2( r ) )
            md += "\n'(< T_c2)' (" + r.name + "): held stable at " + fmt( "%.4f", r.tc3_h ) +
                  " h, a shorter period than T_c2 = " + fmt( "%.4f", r.limits.c2.period_h ) +
                  " h (eta_B had already changed by more than 0.001 in the spin-up). The paper's search starts at "
                  "T_c2 and goes up, so it would report T_c3 >= T_c2: the pile dilated and then held, or T_c2 is "
                  "set by a transient.\n";
    for ( const auto& r : results )
        if ( spunPastFitPeriod( spec, r ) )
            md += "\n'past " + fmt( "%.4g", spec.fit_period_h ) + " h' (" + r.name + "): still intact at " +
                  fmt( "%.4g", spec.fit_period_h ) + " h; its path went on (to " + fmt( "%.4f", r.intact_to_period_h ) +
                  " h intact) at the rate its base sets for the slow phase (the density studies: path 1's "
                  "stages continued).\n";
    for ( const auto& r : results )
        if ( !r.resolution_warning.empty() )
            md += "\n'too coarse' (" + r.name + "): " + r.resolution_warning + ".\n";
    if ( std::any_of( results.begin(), results.end(),
                      []( const CaseResult& r ) { return r.tc3_status == "no branches"; } ) )
    {
        const std::string window =
            spec.search_max_h > 0 ? fmt( "%.4g", spec.search_min_h ) + "-" + fmt( "%.4g", spec.search_max_h ) + " h"
                                  : "spin.period_final_h + 0.5 h";
        md +=
            "\n'no branches': the spin-up wrote no branch checkpoint, i.e. it never reached the T_c3 search window (" +
            window +
            ") before it stopped (a body that fails at slower spin): raise [study] search_max_h above its T_c1 "
            "and T_c2, and remove that case's folder to rerun its spin-up.\n";
    }
    return md;
}

// kappa fits per configuration over densities (Eq. 22): kappa.md's table (empty without two
// densities), kappa.csv, and fig19.csv (Omega_c of every case against rho_B).
struct KappaTables
{
    std::string md, csv, fig19;
};

KappaTables kappaTables( const StudySpec& spec, const std::vector<CaseResult>& results )
{
    std::map<std::string, std::vector<const CaseResult*>> groups;
    for ( const auto& r : results )
        if ( r.complete && std::isfinite( r.bulk_density ) )
            groups[r.configuration].push_back( &r );
    KappaTables t;
    t.csv = "configuration,densities,kappa_1,kappa_1_stderr,rho_c1_kg_m3,kappa_2,kappa_2_stderr,"
            "rho_c2_kg_m3,kappa_3,kappa_3_stderr,rho_c3_kg_m3,fit_period_h\n";
    t.fig19 = "configuration,case,bulk_density_kg_m3,omega_c1_rad_s,omega_c2_rad_s,omega_c3_rad_s\n";
    for ( const auto& [conf, rs] : groups )
    {
        std::map<double, int> densities;
        for ( const auto* r : rs )
        {
            densities[std::round( r->bulk_density )]++;
            t.fig19 += csvField( conf ) + "," + csvField( r->name ) + "," + fmt( "%.6g", r->bulk_density ) + "," +
                       ( r->limits.c1.reached ? fmt( "%.8g", omegaOfPeriod( r->limits.c1.period_h ) ) : "" ) + "," +
                       ( r->limits.c2.reached ? fmt( "%.8g", omegaOfPeriod( r->limits.c2.period_h ) ) : "" ) + "," +
                       ( r->tc3_status == "found" ? fmt( "%.8g", omegaOfPeriod( r->tc3_h ) ) : "" ) + "\n";
        }
        if ( densities.size() < 2 )
            continue;
        std::string mrow = "| " + conf + " | " + std::to_string( densities.size() ) + " |",
                    crow = csvField( conf ) + "," + std::to_string( densities.size() );
        for ( int i = 1; i <= 3; ++i )
        {
            std::vector<double> rho, om;
            for ( const auto* r : rs )
            {
                const SpinLimit& l = i == 1 ? r->limits.c1 : r->limits.c2;
                const bool have = i == 3 ? r->tc3_status == "found" : l.reached;
                if ( !have )
                    continue;
                rho.push_back( r->bulk_density );
                om.push_back( omegaOfPeriod( i == 3 ? r->tc3_h : l.period_h ) );
            }
            if ( rho.size() < 2 )
            {
                mrow += " | |";
                crow += ",,,";
                continue;
            }
            const KappaFit f = fitKappa( rho, om, spec.fit_period_h );
            mrow += " " + fmt( "%.4f", f.kappa ) + " +- " + fmt( "%.4f", f.stderr_kappa ) + " | " +
                    fmt( "%.0f", f.critical_density ) + " |";
            crow += "," + fmt( "%.8g", f.kappa ) + "," + fmt( "%.4g", f.stderr_kappa ) + "," +
                    fmt( "%.8g", f.critical_density );
        }
        t.md += mrow + "\n";
        t.csv += crow + "," + fmt( "%.4g", spec.fit_period_h ) + "\n";
    }
    if ( !t.md.empty() )
        t.md =
            "\n### Critical spin rates against bulk density (Eq. 22; critical densities at T = " +
            fmt( "%.4g", spec.fit_period_h ) +
            " h)\n\n| configuration | densities | kappa_1 | rho_c,1 (kg/m^3) | kappa_2 | rho_c,2 (kg/m^3) | kappa_3 | "
            "rho_c,3 (kg/m^3) |\n|---|---|---|---|---|---|---|---|\n" +
            t.md;
    return t;
}

// The continuum curves of Fig. 23 (theory.csv), 1-60 deg.
std::string theoryCsv()
{
    std::string theory = "phi_deg,kappa_upper,kappa_lower\n";
    for ( double phi = 1; phi <= 60 + 1e-9; phi += 1 )
        theory += fmt( "%.0f", phi ) + "," + fmt( "%.8f", kappaUpperDruckerPrager( phi * units::pi / 180 ) ) + "," +
                  fmt( "%.8f", kappaLowerCentreYield( phi * units::pi / 180, 0.25 ) ) + "\n";
    return theory;
}
} // namespace

std::string writeStudyTables( const StudySpec& spec, const std::vector<CaseResult>& results, bool write )
{
    const fs::path dir( spec.dir );
    std::string given; // the command line's overrides, so that a table says what made it
    for ( const auto& a : spec.command_line.sets )
        given += " `--set " + a + "`";
    const CaseRows rows = caseRows( spec, results );
    const std::string md =
        "## Study " + spec.name + " (" + spec.source + ")\n\n" +
        ( given.empty() ? std::string() : "Command-line overrides:" + given + "\n\n" ) +
        "| case | configuration | label | N | rho_B (kg/m^3) | eta_B initial | phi (deg) | T_c1 (h) | "
        "T_c2 (h) | T_c3 (h) | kappa_3 | failure mode | T_c3 checks |\n"
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n" +
        rows.md + tableNotes( spec, results );
    const KappaTables kappa = kappaTables( spec, results );
    if ( !write )
        return md + kappa.md +
               "\n(--case: these rows only; the study's files (table.csv, holds.csv, ...) hold every case: `rubble "
               "study " +
               spec.source +
               " --tabulate` (with the same --dir and --set) writes them from the jobs finished so far.)\n";
    writeTextFileAtomic( ( dir / "table.md" ).string(), md + kappa.md );
    writeTextFileAtomic(
        ( dir / "table.csv" ).string(),
        "case,configuration,label,n_particles,bulk_density_kg_m3,eta_b_initial,phi_deg,t_c1_h,t_c1_"
        "quantity,t_c2_h,t_c3_h,t_c3_status,kappa_1,kappa_2,kappa_3,failure_mode,first_shed_period_"
        "h,shed_fraction_end,disruption_period_h,holds,resolution_warning,intact_to_period_h,tc3_checks\n" +
            rows.csv );
    writeTextFileAtomic( ( dir / "holds.csv" ).string(),
                         "case,period_h,branch_time_s,verdict,reason," + kHoldColumnsHeader + "\n" + rows.holds );
    const bool checked =
        std::any_of( results.begin(), results.end(), []( const CaseResult& r ) { return !r.checks.empty(); } );
    if ( checked )
        writeTextFileAtomic( ( dir / "checks.csv" ).string(),
                             "case,check,period_h,search_verdict,check_verdict,agrees,reason," + kHoldColumnsHeader +
                                 "\n" + rows.checks );
    writeTextFileAtomic( ( dir / "fig19.csv" ).string(), kappa.fig19 );
    writeTextFileAtomic( ( dir / "theory.csv" ).string(), theoryCsv() );
    if ( !kappa.md.empty() )
    {
        writeTextFileAtomic( ( dir / "kappa.md" ).string(), kappa.md );
        writeTextFileAtomic( ( dir / "kappa.csv" ).string(), kappa.csv );
    }
    return md + kappa.md + "\nfiles: " + ( dir / "table.csv" ).string() + ", holds.csv" +
           ( checked ? ", checks.csv" : "" ) + ", fig19.csv, theory.csv" +
           ( kappa.md.empty() ? "" : ", kappa.md, kappa.csv" ) + " (scripts/plot-study.py " + dir.string() + ")\n";
}
} // namespace rubble
