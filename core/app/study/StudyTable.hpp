#pragma once
// A study's results as files (all written atomically into the study folder) and as the Markdown
// printed at the end:
//   table.md / table.csv   one row per case: configuration, N, rho_B, eta_B initial, phi, T_c1, T_c2,
//                          T_c3, failure mode (the columns of the paper's Tables 3, 4, 6, 7)
//   holds.csv              every hold run of the T_c3 searches with its creep verdict
//   checks.csv             the convergence checks of T_c3 ([study] convergence), beside the search's verdicts
//   kappa.md / kappa.csv   per configuration with >= 2 densities: kappa_i and rho_B^c,i (Table 4, Eq. 22)
//   fig19.csv              critical spin rates against density (scripts/plot-study.py: Fig. 19)
//   theory.csv             the continuum curves kappa(phi) (scripts/plot-study.py: Fig. 23 with the cases)
#include "StudyPlan.hpp"

#include <string>
#include <vector>

namespace rubble
{
// Writes the files (when `write`); returns table.md's text (and kappa.md's when there is a fit).
std::string writeStudyTables( const StudySpec& spec, const std::vector<CaseResult>& results, bool write = true );

// "2.3100", "<= 2.2000", "> 2.6000", "searching", ... as in the table.
std::string formatTc3( const CaseResult& r );

// Omega_c = 2 pi / T and kappa = Omega / sqrt(4 pi G rho / 3).
double omegaOfPeriod( double period_h );
double kappaOf( double period_h, double bulk_density );
} // namespace rubble
