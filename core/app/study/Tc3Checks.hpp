#pragma once
// Convergence checks of a found T_c3 (`[study] convergence`; docs/studies.md, "Convergence checks"):
// the two holds that decide the boundary — the stable one at T_c3 and the creeping one a mark shorter
// — rerun from the same branch checkpoints with one numerical parameter refined:
//   dt2   the time step halved (the branch checkpoint's dt / 2),
//   an2   the analysis interval halved (and the diagnostics rows' with it where theirs is longer:
//         the analysis runs at those rows only), so the creep test sees twice the analysed rows,
//   long  the hold 1.5 times longer.
// A verdict that differs from the search's is a T_c3 that has not converged in that parameter, and
// the table says which way it moves. (k_N and N are other spin-ups: the convergence and ladder studies.)
#include "Tc3Search.hpp"

#include "core/Config.hpp"

#include <string>
#include <vector>

namespace rubble
{
// The accepted names, in the order the checks run.
const std::vector<std::string>& tc3CheckVariants();
// "time step / 2", "analysis interval / 2", "hold x 1.5"
std::string tc3CheckMeaning( const std::string& variant );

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

// What the checks say about T_c3, for the table: "" (none asked), "dt2 an2 long: same verdicts",
// "running (2 of 6 done)", or per variant that disagrees "dt2: 2.3100 h stable (search: creeping),
// T_c3 <= 2.3100 h".
std::string tc3CheckSummary( const std::vector<Tc3Check>& checks );
} // namespace rubble
