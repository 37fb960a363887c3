#include "StudyCommand.hpp"
#include "Subcommand.hpp"

#include "core/Error.hpp"
#include "core/app/study/StudyRunner.hpp"

#include <unistd.h>

#include <algorithm>
#include <climits>
#include <ostream>

namespace rubble
{
namespace
{
// The jobs run this very binary.
std::string selfExecutable()
{
    char buf[PATH_MAX];
    const ssize_t n = readlink( "/proc/self/exe", buf, sizeof buf - 1 );
    if ( n <= 0 )
        throw IoError( "study: cannot find the rubble executable (/proc/self/exe)" );
    buf[n] = 0;
    return buf;
}
} // namespace

int runStudyCommand( const StudyCommandOptions& o, std::ostream& out )
{
    const StudySpec spec = readStudyFile( o.file, { o.sets, o.dir } ); // every --set checked here
    for ( const auto& name : o.cases )
    {
        bool known = false;
        std::string names;
        for ( const auto& c : spec.cases )
        {
            known = known || c.name == name;
            names += ( names.empty() ? "" : ", " ) + c.name;
        }
        if ( !known )
            throw InputError( "--case " + name + ": no such case in " + o.file + "; its cases: " + names );
    }
    if ( o.show_config )
    {
        // Each case's run configuration as its spin-up gets it (before the study's own output keys).
        for ( const auto& c : spec.cases )
            if ( o.cases.empty() || std::find( o.cases.begin(), o.cases.end(), c.name ) != o.cases.end() )
                out << "# case " << c.name << " (configuration " << c.configuration << ")\n"
                    << caseConfig( spec, c ).resolvedToml() << "\n";
        return 0;
    }
    StudyRunOptions ro;
    ro.executable = selfExecutable();
    ro.study_file = o.file;
    ro.parallel_jobs = o.parallel_jobs;
    ro.threads_per_job = o.threads_per_job;
    ro.ranks_per_job = o.ranks_per_job;
    ro.mpi_launcher = o.mpi_launcher;
    ro.only = o.cases;
    ro.piles_only = o.piles_only;
    ro.dry_run = o.dry_run;
    ro.tabulate_only = o.tabulate;
    ro.status_interval_s = o.status_interval_s;
    if ( o.emit_batch )
    {
        const std::string submit = emitBatchScripts( spec, ro );
        out << "Slurm scripts for study " << spec.name << " written; submit them with\n  " << submit << "\n";
        return 0;
    }
    return runStudy( spec, ro, out );
}

Subcommand addStudyCommand( CLI::App& app )
{
    auto o = std::make_shared<StudyCommandOptions>();
    auto* study = app.add_subcommand(
        "study",
        "A study: piles, spin-ups and T_c3 hold runs side by side, then the tables (T_c1-3, phi, kappa fits)" );
    study->add_option( "study", o->file, "Study file (TOML; see configs/studies/)" )
        ->required()
        ->check( CLI::ExistingFile );
    study->add_option( "--parallel-jobs,-j", o->parallel_jobs, "Jobs side by side (default: the study file's)" )
        ->check( CLI::PositiveNumber );
    study->add_option( "--threads-per-job", o->threads_per_job, "Threads of each job (default: the study file's)" )
        ->check( CLI::PositiveNumber );
    study
        ->add_option( "--ranks-per-job", o->ranks_per_job,
                      "MPI ranks of each spin-up and hold (default: the study file's ranks_per_job, 1; "
                      "docs/parallel.md)" )
        ->check( CLI::PositiveNumber );
    study->add_option( "--mpi-launcher", o->mpi_launcher,
                       "How a run starts on R ranks: these words, then R, then the rubble command (default: "
                       "'mpirun --bind-to none -np'; Slurm scripts use 'srun --cpu-bind=none --ntasks')" );
    study->add_option( "--case", o->cases, "Only this case (repeatable)" );
    study->add_option( "--set", o->sets,
                       "Override a key of every case, after the study file's own: section.key=value (repeatable; "
                       "e.g. another asteroid's build.shape_file and build.bulk_density_kg_m3), or of the study "
                       "itself: study.search_max_h=4.0" );
    study->add_option( "--dir", o->dir, "Folder of the study's jobs and tables (default: the study file's dir)" );
    study
        ->add_option( "--status-interval", o->status_interval_s,
                      "Wall seconds between progress reports (simulated time, ETA) of the running jobs; 0: none" )
        ->check( CLI::NonNegativeNumber )
        ->capture_default_str();
    study->add_flag( "--piles-only", o->piles_only, "Build the piles only (a batch script's first stage)" );
    study->add_flag( "--dry-run", o->dry_run, "Print the jobs that would start now; run nothing" );
    study->add_flag( "--show-config", o->show_config,
                     "Print each case's run configuration (base, study, build file, configuration and case sets, "
                     "--set); run nothing" );
    study->add_flag( "--tabulate", o->tabulate, "Write the tables from the jobs finished so far; run nothing" );
    study->add_flag( "--emit-batch", o->emit_batch,
                     "Write Slurm scripts (piles, one array task per case, tables) instead of running" );
    return { study, false, [o] { return runStudyCommand( *o, std::cout ); } };
}
} // namespace rubble
