#include "StudyPlan.hpp"

#include "core/Error.hpp"
#include "core/Hdf5File.hpp"
#include "core/app/pile/PileBuilder.hpp"
#include "core/app/run/GranularDiagnostics.hpp"
#include "core/app/run/JobFolder.hpp"
#include "core/app/run/RunDriver.hpp"
#include "core/app/run/RunParams.hpp"
#include "core/app/run/SpinParams.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace rubble
{
namespace
{
// FNV-1a, 64 bit: a stable name for a pile from the keys that decide it.
std::string stableHash( const std::string& text )
{
    std::uint64_t h = 1469598103934665603ull;
    for ( unsigned char c : text )
    {
        h ^= c;
        h *= 1099511628211ull;
    }
    char buf[24];
    std::snprintf( buf, sizeof buf, "%016llx", static_cast<unsigned long long>( h ) );
    return std::string( buf ).substr( 0, 10 );
}

// A number as TOML text that reads back to the same double.
std::string exact( double v )
{
    char buf[40];
    std::snprintf( buf, sizeof buf, "%.17g", v );
    std::string s = buf;
    return s.find_first_of( ".eEn" ) == std::string::npos ? s + ".0" : s;
}

struct SpinupSeries
{
    std::vector<double> t, T, ba, ca, eta, theta, main, disrupted, internal, rves;
};

SpinupSeries readSeries( const std::string& file )
{
    Hdf5File f( file, Hdf5File::Mode::Read );
    auto col = [&]( const char* name ) { return f.readDataset<double>( std::string( "/diagnostics/" ) + name ); };
    SpinupSeries s;
    s.t = col( "time_s" );
    s.T = col( "spin_period_target_h" );
    s.ba = col( "b_over_a" );
    s.ca = col( "c_over_a" );
    s.eta = col( "eta_b" );
    s.theta = col( "theta_max_deg" );
    s.main = col( "main_body_particles" );
    s.disrupted = col( "disrupted" );
    s.internal = col( "internal_particles" );
    s.rves = col( "rves" );
    return s;
}

// The body's bulk density: initial.bulk_density_kg_m3 where the case scales the pile's masses,
// else the pile's own.
double pileDensity( const Config& cfg )
{
    const InitialParams ip = InitialParams::fromConfig( cfg );
    if ( ip.bulk_density_kg_m3 > 0 )
        return ip.bulk_density_kg_m3;
    const std::string& file = ip.file;
    if ( ip.kind != "file" || !fs::exists( file ) )
        return CaseResult::nan;
    Hdf5File f( file, Hdf5File::Mode::Read );
    return f.hasAttribute( "/pile", "bulk_density_kg_m3" ) ? f.readAttribute<double>( "/pile", "bulk_density_kg_m3" )
                                                           : CaseResult::nan;
}

// The pile job of a case whose configuration builds one; pile_file receives where it is written.
StudyJob pileJob( const StudySpec& spec, const Config& cfg, std::string& pile_file )
{
    std::string keys;
    std::istringstream in( buildKeys( cfg.resolvedToml() ) );
    for ( std::string line; std::getline( in, line ); )
        if ( line.rfind( "output", 0 ) != 0 && line.rfind( "work_dir", 0 ) != 0 )
            keys += line + "\n";
    StudyJob pile;
    pile.kind = JobKind::Pile;
    pile.id = "piles/" + BuildParams::fromConfig( cfg ).name + "-" + stableHash( keys );
    pile.dir = ( fs::path( spec.dir ) / pile.id ).string();
    pile_file = ( fs::path( pile.dir ) / "pile.h5" ).string();
    // Only what decides the pile ([build] and run.seed; defaults elsewhere), so that every case
    // sharing it writes the same job.toml and any of them may resume it.
    Config pc;
    for ( const auto& k : configSchema() )
        if ( k.name.rfind( "build.", 0 ) == 0 || k.name == "run.seed" )
            pc.set( k.name + "=" + formatConfigValue( cfg.value( k.name ) ) );
    pc.set( "build.output=" + pile_file );
    pc.set( "build.work_dir=" + ( fs::path( pile.dir ) / "work" ).string() );
    pile.config_toml = pc.resolvedToml();
    pile.args = { "build", ( fs::path( pile.dir ) / "job.toml" ).string(), "--quiet" };
    return pile;
}

// The spin-up job; sc (the case's configuration) becomes the spin-up's, which the holds start from.
StudyJob spinupJob( const StudySpec& spec, const StudyCase& c, const fs::path& case_dir, Config& sc )
{
    const double lo_h = spec.search_min_h > 0 ? spec.search_min_h : SpinParams::fromConfig( sc ).period_final_h;
    const double hi_h = spec.search_max_h > 0 ? spec.search_max_h : lo_h + 0.5;
    StudyJob spin;
    spin.kind = JobKind::SpinUp;
    spin.id = c.name + "/spinup";
    spin.dir = ( case_dir / "spinup" ).string();
    sc.set( "output.dir=" + spin.dir );
    sc.set( "spin.hold_from_s=-1" );
    if ( spec.search_tc3 )
    {
        sc.set( "spin.branch_period_min_h=" + exact( lo_h ) );
        sc.set( "spin.branch_period_max_h=" + exact( hi_h ) );
        sc.set( "spin.branch_step_h=" + exact( spec.search_step_h ) );
    }
    spin.config_toml = sc.resolvedToml();
    spin.args = { "run", ( fs::path( spin.dir ) / "job.toml" ).string(), "--resume", "--quiet" };
    return spin;
}

// T_c1, T_c2, eta_B,0, N, shedding, disruption and the failure mode from a finished spin-up.
void spinupObservables( const SpinupSeries& s, double time_start_s, CaseResult& res )
{
    res.spinup_done = true;
    res.limits = findSpinLimits( s.t, s.T, s.ba, s.ca, s.eta, time_start_s );
    for ( std::size_t k = 0; k < s.t.size(); ++k )
        if ( s.t[k] >= res.limits.reference_time_s - 1e-9 && std::isfinite( s.eta[k] ) )
        {
            res.eta_b0 = s.eta[k];
            res.resolution_warning = resolutionWarning( s.internal[k], s.rves[k] );
            break;
        }
    const double n0 = s.main.empty() ? 0.0 : s.main.front();
    res.n_particles = static_cast<std::size_t>( n0 );
    const double shed_min = std::max( 1.0, std::ceil( n0 / 1000.0 ) );
    double shed_time = NAN, disruption_time = NAN;
    for ( std::size_t k = 0; k < s.t.size(); ++k )
    {
        if ( std::isnan( shed_time ) && n0 - s.main[k] >= shed_min )
        {
            shed_time = s.t[k];
            res.shed_period_h = s.T[k];
        }
        if ( res.disrupted )
            continue;
        if ( s.disrupted[k] <= 0.5 )
            res.intact_to_period_h = std::fmin( res.intact_to_period_h, s.T[k] ); // fmin skips NaN
        else
        {
            res.disrupted = true;
            res.disruption_period_h = s.T[k];
            disruption_time = s.t[k];
        }
    }
    res.shed_fraction_end = s.main.empty() || n0 <= 0 ? NAN : 1.0 - s.main.back() / n0;
    res.failure_mode =
        firstFailureMode( shed_time, res.limits.c2.reached ? res.limits.c2.time_s : NAN, disruption_time );
}

// Replays the search rounds over the branch marks: returns the holds of the first round that is not
// finished (to run now); once the search is decided (T_c3, its status and phi in res), the convergence
// checks not finished yet; none when all is done.
std::vector<StudyJob> searchTc3( const StudySpec& spec, const StudyCase& c, const fs::path& case_dir, const Config& sc,
                                 const std::vector<Branch>& br, const SpinupSeries& s, CaseResult& res )
{
    if ( br.empty() )
    {
        res.tc3_status = "no branches";
        return {};
    }
    const int K = static_cast<int>( br.size() );
    int start = 0; // the mark at or just above T_c2 (the lowest when T_c2 was not reached)
    if ( res.limits.c2.reached )
    {
        start = K - 1;
        for ( int k = 0; k < K; ++k )
            if ( br[k].mark_h >= res.limits.c2.period_h - 1e-9 )
            {
                start = k;
                break;
            }
    }
    auto holdDir = [&]( int idx ) { return ( case_dir / markName( br[idx].mark_h ) ).string(); };
    // The configuration of a hold from mark idx's branch checkpoint, writing to `dir` (the search's
    // hold; a convergence check changes one key of it).
    auto holdConfig = [&]( int idx, const std::string& dir )
    {
        Config hc = sc;
        hc.set( "output.dir=" + dir );
        hc.set( "spin.hold_from_s=" + exact( br[idx].time_s ) );
        hc.set( "run.t_end_s=" + exact( br[idx].time_s + spec.hold_s ) );
        hc.set( "spin.branch_period_max_h=0" );
        return hc;
    };
    auto holdJob = [&]( int idx )
    {
        StudyJob h;
        h.kind = JobKind::Hold;
        h.id = c.name + "/" + markName( br[idx].mark_h );
        h.dir = holdDir( idx );
        h.config_toml = holdConfig( idx, h.dir ).resolvedToml();
        return h;
    };
    auto runArgs = [&]( StudyJob& h, int idx )
    {
        const std::string conf = ( fs::path( h.dir ) / "job.toml" ).string();
        if ( latestCheckpoint( h.dir ).empty() )
            h.args = { "run", conf, "--restart", br[idx].file, "--quiet" };
        else
            h.args = { "run", conf, "--resume", "--quiet" };
    };
    // The finished holds on disk, then the search replayed over them round by round (replaySearch):
    // the same marks whichever of a round's holds finished first, across stops and for any -j. (A
    // finished hold at a mark the rounds do not reach, e.g. from an earlier rubble's search rule,
    // is not counted.)
    std::vector<int> known( K, -1 );
    std::vector<HoldResult> finished( K );
    for ( int idx = 0; idx < K; ++idx )
    {
        if ( !fs::exists( holdDir( idx ) ) ) // (most marks are never held: no configuration to build)
            continue;
        const StudyJob h = holdJob( idx );
        if ( !jobFinished( h ) )
            continue;
        HoldResult& r = finished[idx];
        r = holdVerdict( ( fs::path( h.dir ) / "diagnostics.h5" ).string(), br[idx].time_s, spec.creep_eta_events,
                         spec.creep_lift_off );
        r.mark_h = br[idx].mark_h;
        r.branch_time_s = br[idx].time_s;
        known[idx] = holdVerdictCode( r );
    }
    const SearchReplay replay = replaySearch( known, start, spec.parallel_jobs );
    const std::vector<int>& verdict = replay.verdict;
    for ( int idx = 0; idx < K; ++idx )
        if ( verdict[idx] >= 0 )
            res.holds.push_back( finished[idx] );
    if ( !replay.pending.empty() )
    {
        std::vector<StudyJob> pending;
        for ( int idx : replay.pending )
        {
            StudyJob h = holdJob( idx );
            runArgs( h, idx );
            pending.push_back( h );
        }
        res.tc3_status = "searching";
        res.search_state = searchState( verdict, br, spec.parallel_jobs, res.holds.size() );
        return pending;
    }
    const int hi = searchBracket( verdict ).hi;
    if ( hi == K )
    {
        res.tc3_status = "above";
        res.tc3_h = br.back().mark_h;
        return {};
    }
    res.tc3_status = hi == 0 ? "at most" : "found";
    res.tc3_h = br[hi].mark_h;
    // phi = max theta_max while T is within one grid step of T_c3 (SPEC), before any disruption.
    const double w = std::max( 0.01, spec.search_step_h ) + 1e-9;
    double phi = -INFINITY;
    for ( std::size_t k = 0; k < s.t.size(); ++k )
        if ( s.disrupted[k] < 0.5 && std::abs( s.T[k] - res.tc3_h ) <= w && std::isfinite( s.theta[k] ) )
            phi = std::max( phi, s.theta[k] );
    res.phi_deg = std::isfinite( phi ) ? phi : NAN;

    // 4. The convergence checks ([study] convergence; Tc3Checks.hpp): the two holds that decide the
    //    boundary, the stable one at T_c3 and the creeping one a mark shorter, rerun with one parameter
    //    refined; a check that disagrees follows the boundary a mark at a time (nextCheckMark) to its
    //    own T_c3. They do not move the search's T_c3 (the table reports what they say beside it).
    std::vector<int> decisive = { hi };
    if ( hi > 0 && verdict[hi - 1] > kStable )
        decisive.push_back( hi - 1 );
    // The search's verdict at a mark; at one it did not hold, the one its bracket implies.
    auto searchCreeps = [&]( int idx ) { return verdict[idx] >= 0 ? verdict[idx] > kStable : idx < hi; };
    std::vector<StudyJob> pending;
    for ( const auto& v : spec.convergence )
    {
        std::map<int, int> held; // this check's verdicts by mark
        std::vector<int> marks = decisive;
        while ( !marks.empty() )
        {
            bool waiting = false;
            for ( int idx : marks )
            {
                StudyJob h;
                h.kind = JobKind::Hold;
                h.id = c.name + "/" + checkName( v, br[idx].mark_h );
                h.dir = ( case_dir / checkName( v, br[idx].mark_h ) ).string();
                Config hc = holdConfig( idx, h.dir );
                applyTc3Check( v, hc, br[idx].file, br[idx].time_s, spec.hold_s );
                h.config_toml = hc.resolvedToml();
                Tc3Check check;
                check.variant = v;
                check.mark_h = br[idx].mark_h;
                check.search_creeping = searchCreeps( idx );
                if ( jobFinished( h ) )
                {
                    check.done = true;
                    check.result = holdVerdict( ( fs::path( h.dir ) / "diagnostics.h5" ).string(), br[idx].time_s,
                                                spec.creep_eta_events, spec.creep_lift_off );
                    check.result.mark_h = br[idx].mark_h;
                    check.result.branch_time_s = br[idx].time_s;
                    held[idx] = holdVerdictCode( check.result );
                }
                else
                {
                    runArgs( h, idx );
                    pending.push_back( h );
                    waiting = true;
                }
                res.checks.push_back( check );
            }
            if ( waiting )
                break;
            // Followed only where the check disagrees with the search (an agreeing pair is the boundary).
            const bool agrees = std::all_of(
                marks.begin(), marks.end(), [&]( int idx ) { return ( held[idx] > kStable ) == searchCreeps( idx ); } );
            const int next = agrees && marks == decisive ? -1 : nextCheckMark( held, K, kMaxCheckMarks );
            marks.clear();
            if ( next >= 0 )
                marks.push_back( next );
        }
    }
    return pending;
}
} // namespace

const char* jobKindName( JobKind k )
{
    switch ( k )
    {
    case JobKind::Pile:
        return "pile";
    case JobKind::SpinUp:
        return "spin-up";
    case JobKind::Hold:
        return "hold";
    }
    return "?";
}

namespace
{
[[noreturn]] void refuseChangedJobFolder( const StudyJob& job )
{
    // Name what changed (a study file or base edited since; a key a newer rubble's base sets), and
    // how to go on either way.
    const auto diffs = JobFolder( job.dir ).configDifferences( job.config_toml );
    constexpr std::size_t kNamed = 6;
    std::string what, resume;
    for ( std::size_t k = 0; k < diffs.size() && k < kNamed; ++k )
    {
        what += ( k ? "; " : "" ) + diffs[k].text();
        if ( diffs[k].key.rfind( "output.", 0 ) != 0 && !diffs[k].was.empty() )
            resume += " --set " + diffs[k].key + "=" + diffs[k].was;
    }
    if ( diffs.size() > kNamed )
        what += "; and " + std::to_string( diffs.size() - kNamed ) + " more";
    throw InputError( "study job " + job.id + " in '" + job.dir +
                      "' ran with another configuration than the study file now gives (the study file or its "
                      "base changed since" +
                      ( what.empty() ? std::string( "; compare its job.toml" ) : ": " + what + " (job -> now)" ) +
                      "): remove that folder to rerun the job" +
                      ( resume.empty() || diffs.size() > kNamed ? std::string( ", or restore the study" )
                                                                : ", or continue it as it ran with" + resume ) );
}
} // namespace

bool jobDone( const StudyJob& job ) { return JobFolder( job.dir ).done(); }

bool jobFinished( const StudyJob& job )
{
    if ( !jobDone( job ) )
        return false;
    // (A pile's folder is named by the hash of its [build] keys and seed, so another build is another
    // folder; piles of earlier versions hold the whole configuration of the case that built them.)
    if ( job.kind != JobKind::Pile && JobFolder( job.dir ).ranOtherConfig( job.config_toml ) )
        refuseChangedJobFolder( job );
    return true;
}

void prepareJob( const StudyJob& job )
{
    fs::create_directories( job.dir );
    const JobFolder folder( job.dir );
    if ( folder.ranOtherConfig( job.config_toml ) && ( jobDone( job ) || !latestCheckpoint( job.dir ).empty() ) )
        refuseChangedJobFolder( job );
    folder.writeConfig( job.config_toml );
}

void markJobDone( const StudyJob& job ) { JobFolder( job.dir ).markDone( job.id ); }

StudyPlan::StudyPlan( StudySpec spec ) : _spec( std::move( spec ) ) {}

bool StudyPlan::complete() const
{
    return std::all_of( _results.begin(), _results.end(), []( const CaseResult& r ) { return r.complete; } );
}

void StudyPlan::refresh( const std::vector<std::string>& only )
{
    _ready.clear();
    _results.clear();
    for ( const auto& c : _spec.cases )
        if ( only.empty() || std::find( only.begin(), only.end(), c.name ) != only.end() )
            planCase( c );
    // Two cases sharing a pile ask for it twice.
    std::vector<StudyJob> unique;
    for ( auto& j : _ready )
        if ( std::none_of( unique.begin(), unique.end(), [&]( const StudyJob& u ) { return u.id == j.id; } ) )
            unique.push_back( std::move( j ) );
    _ready = std::move( unique );
    orderReadyJobs( _ready, _spec.rows_first );
}

void orderReadyJobs( std::vector<StudyJob>& jobs, bool rows_first )
{
    // Piles unlock spin-ups, spin-ups are the long jobs (hours), holds the short ones (minutes):
    // longest first keeps the slots full to the end (a spin-up started last runs alone). Rows first
    // (study.order = "rows") takes a spun-up case's holds before the next spin-up, so a study stopped
    // early has whole rows rather than every case half done; the verdicts are the same either way.
    const int spin = rows_first ? 2 : 1;
    const int hold = rows_first ? 1 : 2;
    auto rank = [&]( JobKind k ) { return k == JobKind::Pile ? 0 : k == JobKind::SpinUp ? spin : hold; };
    std::stable_sort( jobs.begin(), jobs.end(),
                      [&]( const StudyJob& a, const StudyJob& b ) { return rank( a.kind ) < rank( b.kind ); } );
}

std::vector<StudyJob> StudyPlan::firstJobs() const
{
    StudyPlan copy( _spec );
    copy.refresh();
    return copy._ready;
}

void StudyPlan::planCase( const StudyCase& c )
{
    CaseResult res;
    res.name = c.name;
    res.configuration = c.configuration;
    res.label = c.label;
    Config cfg = caseConfig( _spec, c );
    const fs::path case_dir = fs::path( _spec.dir ) / c.name;
    auto wait = [&]( std::vector<StudyJob> jobs )
    {
        _ready.insert( _ready.end(), jobs.begin(), jobs.end() );
        _results.push_back( res );
    };

    // 1. The pile (shared by the cases with the same [build] keys and seed).
    if ( InitialParams::fromConfig( cfg ).kind == "build" )
    {
        std::string pile_file;
        const StudyJob pile = pileJob( _spec, cfg, pile_file );
        if ( !jobFinished( pile ) )
            return wait( { pile } );
        cfg.set( "initial.kind=file" );
        cfg.set( "initial.file=" + pile_file );
    }

    // 2. The spin-up, with branch checkpoints over the search window.
    Config sc = cfg;
    const StudyJob spin = spinupJob( _spec, c, case_dir, sc );
    res.bulk_density = pileDensity( cfg );
    if ( !jobFinished( spin ) )
        return wait( { spin } );
    const SpinupSeries s = readSeries( ( fs::path( spin.dir ) / "diagnostics.h5" ).string() );
    spinupObservables( s, SpinParams::fromConfig( cfg ).time_start_s, res );
    if ( !_spec.search_tc3 )
    {
        res.complete = true;
        _results.push_back( res );
        return;
    }

    // 3. The T_c3 search: rounds of hold runs branched from the spin-up (StudyPlan.hpp).
    std::vector<StudyJob> pending = searchTc3( _spec, c, case_dir, sc, readBranches( spin.dir ), s, res );
    if ( !pending.empty() )
        return wait( pending );
    res.complete = true;
    _results.push_back( res );
}
std::string firstFailureMode( double shed_s, double c2_s, double disruption_s )
{
    const double inf = INFINITY;
    const double shed = std::isnan( shed_s ) ? inf : shed_s, c2 = std::isnan( c2_s ) ? inf : c2_s,
                 gone = std::isnan( disruption_s ) ? inf : disruption_s;
    if ( shed == inf && c2 == inf && gone == inf )
        return "none";
    if ( shed < c2 && shed <= gone )
        return "surface shedding";
    if ( c2 <= gone )
        return "interior dilation";
    return "global disruption";
}
} // namespace rubble
