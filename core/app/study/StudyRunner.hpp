#pragma once
// Runs a study's jobs: side by side on the local cores (each a `rubble` child process with its own
// threads, its output in the job's log.txt), resumable (finished jobs are never rerun, interrupted
// ones resume from their checkpoints), or emitted as Slurm batch scripts (a pile job, then one array
// task per case, then the tables).
#include "StudyPlan.hpp"

#include <iosfwd>
#include <string>
#include <vector>

namespace rubble
{
struct StudyRunOptions
{
    std::string executable;        // the rubble binary the jobs run (normally this one)
    std::string study_file;        // for the batch scripts
    int parallel_jobs = 0;         // 0: the study file's
    int threads_per_job = 0;       // 0: the study file's
    int ranks_per_job = 0;         // MPI ranks of each spin-up and hold run; 0: the study file's
    std::string mpi_launcher;      // how a run starts on R ranks: "<launcher> R rubble run ..." (empty: mpirun)
    std::vector<std::string> only; // case names (empty: all)
    bool piles_only = false;       // stop after the piles (the batch scripts' first stage)
    bool dry_run = false;          // print the jobs that would start now, run nothing
    bool tabulate_only = false;    // write the tables from the jobs finished so far
    double status_interval_s = 60; // wall seconds between progress reports of the running jobs (0: none)
};

// Returns the exit status: 0 complete, 130 interrupted (rerun to resume), 4 a job failed.
int runStudy( const StudySpec& spec, const StudyRunOptions& o, std::ostream& out );

// Writes <dir>/batch/{piles,cases,tables}.sbatch and submit.sh; returns the submit script's path.
std::string emitBatchScripts( const StudySpec& spec, const StudyRunOptions& o );
} // namespace rubble
