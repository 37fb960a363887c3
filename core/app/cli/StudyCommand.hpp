#pragma once
// `rubble study STUDY.toml`: the critical-limits studies (docs/studies.md).
#include <iosfwd>
#include <string>
#include <vector>

namespace rubble
{
struct StudyCommandOptions
{
    std::string file;
    int parallel_jobs = 0, threads_per_job = 0, ranks_per_job = 0; // 0: the study file's
    std::string mpi_launcher;
    double status_interval_s = 60;
    std::vector<std::string> cases;
    std::vector<std::string> sets; // --set, applied to every case last
    std::string dir;               // --dir: instead of the study file's [study] dir
    bool piles_only = false, dry_run = false, tabulate = false, emit_batch = false, show_config = false;
};

// Returns the exit status (0 complete, 130 interrupted, 4 a job failed).
int runStudyCommand( const StudyCommandOptions& o, std::ostream& out );
} // namespace rubble
