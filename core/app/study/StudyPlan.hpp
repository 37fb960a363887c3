#pragma once
// The job graph of a study, recomputed from what is on disk each time it is asked (so a killed
// study resumes exactly where it stopped): per case a pile (when the base builds one; cases with
// the same [build] keys share it), a spin-up with branch checkpoints over the search window, then
// the hold runs of the T_c3 search, chosen round by round from the verdicts of the rounds before.
// A job is done when its folder holds `job.done`; its configuration is `job.toml` there.
#include "StudyFile.hpp"
#include "Tc3Checks.hpp"
#include "Tc3Search.hpp"

#include "core/app/run/SpinLimits.hpp"

#include <limits>
#include <string>
#include <vector>

namespace rubble
{
enum class JobKind
{
    Pile,
    SpinUp,
    Hold
};
const char* jobKindName( JobKind k );

struct StudyJob
{
    std::string id; // "piles/p0123abcd", "HCP/spinup", "HCP/hold_T2.3100h"
    JobKind kind = JobKind::SpinUp;
    std::string dir; // the job's folder (job.toml, log.txt, job.done, its outputs)
    std::string config_toml;
    std::vector<std::string> args; // rubble's arguments (subcommand first), without threads
};

// One row of the study's table (Table 3 / 4 / 6 / 7 columns), from a case's finished jobs.
struct CaseResult
{
    static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    std::string name, configuration, label;
    bool spinup_done = false, complete = false;
    std::size_t n_particles = 0;
    double bulk_density = nan, eta_b0 = nan;
    std::string resolution_warning; // resolutionWarning() at the spin-up's reference row ("" = fine)
    SpinLimits limits;
    // T_c3: "found" (stable there, creeping 1 step shorter), "at most" (stable at every mark down to
    // the window's shortest), "above" (creeping at every mark up to the window's longest),
    // "not searched", "no branches" (the spin-up wrote none), "searching".
    std::string tc3_status = "not searched";
    double tc3_h = nan, phi_deg = nan;
    std::vector<HoldResult> holds; // in the order they were decided
    std::string search_state;      // while searching: the bracket so far and what is left (progress)
    std::vector<Tc3Check> checks;  // [study] convergence: the decisive holds rerun refined (Tc3Checks.hpp)
    // Failure mode from direct observables: which came first in the spin-up, surface shedding
    // (main body lost >= max(1, N/1000) particles), interior dilation (T_c2) or a global
    // disruption (the shape or packing broke without either first; firstFailureMode).
    std::string failure_mode = "none";
    double shed_period_h = nan, shed_fraction_end = nan;
    bool disrupted = false;
    double disruption_period_h = nan;
    // The shortest path period the spin-up reached with the body intact (up to its first disrupted
    // row, or its end): a case spun on past the study's fit_period_h (2.26 h) is marked in the table.
    double intact_to_period_h = nan;
};

// The failure mode of a spin-up from the times (s) its events were first seen (NaN: never): the
// earliest of surface shedding, interior dilation (T_c2) and global disruption, or "none"; shedding
// wins a tie with T_c2, both win a tie with the disruption they caused.
std::string firstFailureMode( double shed_s, double c2_s, double disruption_s );

// The order jobs start in when slots free up: piles, then spin-ups, then holds (case order within
// each kind; the long jobs first, so that no spin-up is left to run alone at the end); with
// rows_first (study.order = "rows") piles, then holds, then spin-ups.
void orderReadyJobs( std::vector<StudyJob>& jobs, bool rows_first = false );

class StudyPlan
{
  public:
    explicit StudyPlan( StudySpec spec );

    // Re-reads the study folder: jobs ready to run now (inputs done, not done themselves), in a fixed
    // order, and every case's result so far. `only`: restrict to these case names (empty: all).
    void refresh( const std::vector<std::string>& only = {} );
    const std::vector<StudyJob>& ready() const { return _ready; }
    const std::vector<CaseResult>& results() const { return _results; }
    bool complete() const;

    const StudySpec& spec() const { return _spec; }
    // Every job the study can name before running anything (piles, spin-ups): for dry runs.
    std::vector<StudyJob> firstJobs() const;

  private:
    void planCase( const StudyCase& c );
    StudySpec _spec;
    std::vector<StudyJob> _ready;
    std::vector<CaseResult> _results;
};

bool jobDone( const StudyJob& job );
// jobDone, and refuses (InputError naming the folder) a finished run whose job.toml is not the
// configuration the study now gives: its results would answer another question.
bool jobFinished( const StudyJob& job );
// Creates the job's folder and job.toml; refuses when a finished job there ran another configuration.
void prepareJob( const StudyJob& job );
void markJobDone( const StudyJob& job );

} // namespace rubble
