#pragma once
// The T_c3 search of a study (SPEC "Critical spin limits"; paper Sec. 3.3), as pure functions of
// what is on disk: the branch checkpoints a spin-up listed (branches.csv), the creep verdict of a
// finished hold, and the rounds of marks to hold next from the verdicts so far. StudyPlan turns the
// rounds into hold jobs.
#include "analysis/CriticalLimits.hpp"

#include <cmath>
#include <cstddef>

#include <string>
#include <vector>

namespace rubble
{
// One branch checkpoint of a spin-up: the 0.01 h mark, the time it was written, its file.
struct Branch
{
    double mark_h = 0, time_s = 0;
    std::string file;
};

// branches.csv of the spin-up in dir (SpinBranches), sorted by mark (shortest first), one per mark.
std::vector<Branch> readBranches( const std::string& dir );

// The hold folder of a mark: "hold_T2.3100h".
std::string markName( double mark_h );

// One hold of the search: its mark, the branch it started from, and the verdict with its reason.
struct HoldResult
{
    double mark_h = 0, branch_time_s = 0;
    bool creeping = false;
    bool disrupted = false; // the body disrupted during the hold (creeping beyond doubt)
    std::string reason;
    double hold_s = 0;       // how long it was held (the rows from the branch on)
    CreepVerdict verdict;    // the creep test's trends (holds.csv writes them for every hold)
    double lift_off_s = NAN; // the first surface lift-off in the hold (liftOffTime), NaN: none
};

// A hold's verdict as the search reads it (nextSearchRound, searchBracket).
enum HoldVerdict : int
{
    kUnheld = -1,
    kStable = 0,
    kCreeping = 1,  // a significant trend of the creep test: confirmed only by the next shorter mark
    kDisrupted = 2, // creeping without doubt
};
int holdVerdictCode( const HoldResult& r );

// The creep verdict of a hold run from its diagnostics (rows from hold_from_s on); a hold that
// disrupts counts as creeping. `eta_events`: an eta_B fall carried by one event is not creep
// (CreepTestOptions::eta_events; the study key creep_eta_events). `lift_off`: a hold in which a sphere
// lifts off the surface (liftOffTime) creeps too (the study key creep_lift_off).
HoldResult holdVerdict( const std::string& diagnostics_file, double hold_from_s, bool eta_events = false,
                        bool lift_off = false );

// The next round of T_c3 candidates (indices into the sorted marks) from the verdicts so far
// (HoldVerdict per mark), or empty when the search is decided. The first round is the mark at or
// just above T_c2 (`start`). While only one side of the boundary is known, the rounds gallop away
// from the start (start ± 1, 2, 4, 8, ... marks, `width` of them per round, the window's end last);
// once a creeping mark lies below a stable one, they split the bracket into up to `width` + 1 parts
// (bisection for width 1). T_c3 is usually within a few marks of T_c2, where the gallop takes 2-4
// holds where a bisection of the whole window took 6-9 (table3-small's PP1: 9).
// A closed bracket whose creeping side is a trend (kCreeping, not a disruption) is confirmed by
// the next shorter mark: creeping there too, the search is decided; stable there, the trend was a
// false alarm or a passing event, that stable mark is now the shortest, and the search goes on below.
std::vector<int> nextSearchRound( const std::vector<int>& verdict, int start, int width );

// The search replayed round by round from the holds finished so far (`known`: a verdict per mark, -1
// where none): each round is planned from the verdicts of the rounds before it alone, so the marks
// held do not depend on the order in which a round's holds finish, on stops or on the job slots.
// `verdict`: the replayed rounds' verdicts (a finished hold at a mark no round reaches does not
// count); `pending`: the unfinished marks of the first unfinished round, empty when decided.
struct SearchReplay
{
    std::vector<int> verdict, pending;
};
SearchReplay replaySearch( const std::vector<int>& known, int start, int width );

// Whether the creep at mark k needs no further hold: a disruption, the window's shortest mark, or
// creeping at the next shorter mark too.
bool creepConfirmed( const std::vector<int>& verdict, int k );

// The search's bracket from the verdicts: hi = the shortest stable mark (size() when none), lo = the
// longest creeping mark below it (-1 when none); T_c3 lies in (lo, hi].
struct SearchBracket
{
    int lo = -1, hi = 0;
};
SearchBracket searchBracket( const std::vector<int>& verdict );

// "4 hold(s) decided; creeping at 2.53 h; stable at 2.59 h; 5 mark(s) open: about 2 more round(s) of up
// to 2 hold(s)" ((P + 1)-section of the open marks; a progress hint, not a bound).
std::string searchState( const std::vector<int>& verdict, const std::vector<Branch>& br, int width,
                         std::size_t decided );
} // namespace rubble
