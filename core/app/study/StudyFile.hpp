#pragma once
// A study file (`rubble study STUDY.toml`): one base run configuration, the cases that vary it (a
// configuration, a density, a spin-up path, a material set) and how to search T_c3. Parsed and
// checked here (host only: toml++); every error names the file, the key or case, the value and what
// is accepted. Documented in docs/studies.md.
#include "core/Config.hpp"

#include <string>
#include <vector>

namespace rubble
{
struct StudyCase
{
    std::string name;                    // unique; names the case's folder
    std::string configuration;           // the table's first column (default: name); kappa fits group by it
    std::string label;                   // what varies in this case (free text, e.g. "path 2", "mu_S = 0.5")
    std::string build_file;              // a builder file (configs/build-*.toml) whose [build] keys apply first
                                         // (the case's own, else its [configuration.<name>] table's)
    std::vector<std::string> build_sets; // those keys as "build.key=value", read once with the study
    std::vector<std::string> sets;       // "section.key=value" overrides of the base configuration: the
                                         // [configuration.<name>] table's set, then the case's own
    std::size_t configuration_sets = 0;  // how many of `sets` came from the [configuration.<name>] table
};

// `rubble study --set ... --dir ...`, as given: "study.key=value" replaces a key of the [study]
// table; any other "section.key=value" applies to every case after its own sets (the command line
// wins, as for `rubble run --set`: e.g. another asteroid's build.shape_file and density); dir
// replaces [study] dir. Kept in the spec for the tables and the batch scripts.
struct StudyOverrides
{
    std::vector<std::string> sets;
    std::string dir;
};

struct StudySpec
{
    std::string source;      // the study file
    std::string name, dir;   // dir: where every job's folder goes
    std::string base_config; // run configuration every case starts from (path as resolved)
    Config base;             // ... as read once, when the study file is
    int parallel_jobs = 1, threads_per_job = 1;
    int ranks_per_job = 1;         // MPI ranks of each spin-up and hold (docs/parallel.md)
    std::vector<std::string> sets; // overrides applied to every case before its own
    StudyOverrides command_line;   // already applied: study.* to the fields above, the rest in caseConfig
    bool search_tc3 = true;
    double hold_s = 40000.0;                   // hold duration of each T_c3 candidate, s
    double search_min_h = 0, search_max_h = 0; // branch window (0: from spin.period_final_h, +0.5 h)
    double search_step_h = 0.01;               // the grid of T_final candidates
    double fit_period_h = 2.26;                // critical densities are solved at this period
    bool creep_eta_events = false;             // an eta_B fall carried by one event is not creep (holds' verdicts)
    bool creep_lift_off = false;               // a sphere lifting off the surface in a hold is creep (holds' verdicts)
    std::vector<std::string> convergence;      // checks of a found T_c3 (Tc3Checks.hpp): dt2, an2, long
    std::vector<std::string> batch_header;     // extra lines for the emitted batch scripts
    bool rows_first = false;                   // order = "rows": holds before other cases' spin-ups (orderReadyJobs)
    std::vector<StudyCase> cases;
};

StudySpec readStudyFile( const std::string& path, const StudyOverrides& command_line = {} );
StudySpec parseStudy( const std::string& toml_text, const std::string& source, const std::string& base_dir,
                      const StudyOverrides& command_line = {} );
bool isStudyKeySet( const std::string& assignment ); // "study.key=value" (else a case key)

// The case's run configuration: the base file, then the study's sets, then the [build] keys given in
// the case's build_file (all but build.output and build.work_dir, which the study sets), then the
// case's sets, then the command line's (each validated as a --set on the command line, with the case
// named in the message).
Config caseConfig( const StudySpec& spec, const StudyCase& c );
} // namespace rubble
