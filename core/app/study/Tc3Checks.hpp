#pragma once
// Convergence checks of a found T_c3 (`[study] convergence`; docs/studies.md, "Convergence checks"):
// the two holds that decide the boundary — the stable one at T_c3 and the creeping one a mark shorter
// — rerun from the same branch checkpoints with one numerical parameter refined:
//   dt2   the time step halved (the branch checkpoint's dt / 2),
//   an2   the analysis interval halved (and the diagnostics rows' with it where theirs is longer:
//         the analysis runs at those rows only), so the creep test sees twice the analysed rows,
//   long  the hold 1.5 times longer,
//   long2 the hold twice as long (with long: two hold lengths past the search's, for a T_c3 that
//         moves with the first; docs/results/ladder-hcp-rcp, HCP-10k's T_c3 against the hold length).
// A verdict that differs from the search's is a T_c3 that has not converged in that parameter: the
// check then follows the boundary, one mark at a time (nextCheckMark), until it has its own T_c3,
// and the table gives it beside the search's. (k_N and N are other spin-ups: the convergence and ladder studies.)
#include "Tc3Search.hpp"

#include "core/Config.hpp"

#include <map>
#include <string>
#include <vector>

namespace rubble
{
// The accepted names, in the order the checks run.
const std::vector<std::string>& tc3CheckVariants();
// "time step / 2", "analysis interval / 2", "hold x 1.5", "hold x 2"
std::string tc3CheckMeaning( const std::string& variant );
// The accepted names with their meanings, for errors: "\"dt2\" (time step / 2), ...".
std::string tc3CheckAccepted();

// The hold folder of a check: "check_dt2_T2.3100h".
std::string checkName( const std::string& variant, double mark_h );

// The hold's configuration (as the search ran it from branch_file at hold_from_s for hold_s seconds)
// turned into the variant's: run.dt_s, analysis.interval_s (with output.diagnostics_interval_s) or
// run.t_end_s changed.
void applyTc3Check( const std::string& variant, Config& hold, const std::string& branch_file, double hold_from_s,
                    double hold_s );

// One check: the variant, the mark, the search's verdict there and (when done) the check's.
struct Tc3Check
{
    std::string variant;
    double mark_h = 0;
    bool search_creeping = false;
    bool done = false;
    HoldResult result;
    bool agrees() const { return done && result.creeping == search_creeping; }
};

// The next mark a check holds (an index into the sorted marks), from its verdicts so far (mark index
// -> kStable, kCreeping or kDisrupted), or -1: one above its highest creeping mark until that mark is
// held (then the check's T_c3 is that mark), one below its lowest mark while none creeps; -1 at the
// ends of the marks and once the check holds max_marks marks. The search's own rule assumes creep
// monotone in the period; a stable mark below a creeping one is passed over, as there.
int nextCheckMark( const std::map<int, int>& verdicts, int marks, int max_marks );
constexpr int kMaxCheckMarks = 6; // the two decisive marks and four followed (a boundary 4 steps away)

// What the checks say about T_c3, for the table: "" (none asked), "dt2 an2 long: same verdicts",
// "running (2 of 6 done)", or per variant that disagrees the marks where it does and its T_c3:
// "dt2: 2.3100 h stable (search: creeping): T_c3 <= 2.3100 h" while it follows the boundary down,
// "long: 2.4100 h creeping, 2.4200 h creeping (search: stable): T_c3 2.4300 h (search: 2.4100 h)"
// once it has it.
std::string tc3CheckSummary( const std::vector<Tc3Check>& checks );
} // namespace rubble
