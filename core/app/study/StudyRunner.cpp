#include "StudyRunner.hpp"

#include "StudyTable.hpp"

#include "core/Config.hpp"
#include "core/CpuBudget.hpp"
#include "core/Error.hpp"
#include "core/FolderLock.hpp"
#include "core/Hdf5File.hpp"
#include "core/StopSignals.hpp"
#include "core/app/run/RunParams.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <ostream>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace rubble
{
namespace
{
struct Running
{
    StudyJob job;
    std::chrono::steady_clock::time_point start;
    double t_end = 0;                    // the run's run.t_end_s (0: a pile)
    double first_t = -1, first_wall = 0; // first progress sample: simulated time, wall seconds
    std::string stage;                   // a pile's current packing step ("2-shake"), for its rate
};

// A random pile's packing steps run one after another in <job>/work/<step>/ (stage.toml, diagnostics,
// "done" when finished): the first unfinished one, with its run.t_end_s; false when there is none.
bool currentPileStage( const StudyJob& job, std::string& name, std::string& diag, double& t_end )
{
    std::vector<fs::path> steps;
    std::error_code ec;
    for ( const auto& e : fs::directory_iterator( fs::path( job.dir ) / "work", ec ) )
        if ( e.is_directory() && fs::exists( e.path() / "stage.toml" ) )
            steps.push_back( e.path() );
    std::sort( steps.begin(), steps.end() );
    for ( const auto& d : steps )
    {
        if ( fs::exists( d / "done" ) )
            continue;
        try
        {
            t_end = RunParams::fromConfig( Config::fromFile( ( d / "stage.toml" ).string() ) ).t_end_s;
        }
        catch ( const std::exception& )
        {
            return false;
        }
        name = d.filename().string();
        diag = ( d / "diagnostics.h5" ).string();
        return true;
    }
    return false;
}

// "HCP/spinup: t = 125000 of 331000 s, ETA 9.0 min" (a pile: "step 2-shake: t = ...") from the
// run's diagnostics table (written atomically by the job, so it can be read while the job runs).
std::string progressLine( Running& r, double wall_now )
{
    std::string line = "  " + r.job.id;
    std::string diag = ( fs::path( r.job.dir ) / "diagnostics.h5" ).string();
    double t_end = r.t_end;
    if ( r.job.kind == JobKind::Pile )
    {
        std::string stage;
        if ( !currentPileStage( r.job, stage, diag, t_end ) )
            return line + ": running\n";
        line += " step " + stage;
        if ( stage != r.stage ) // a new step: its own rate
        {
            r.stage = stage;
            r.first_t = -1;
        }
    }
    if ( t_end <= 0 || !fs::exists( diag ) )
        return line + ": running\n";
    double t = 0;
    try
    {
        Hdf5File f( diag, Hdf5File::Mode::Read );
        const auto ts = f.readDataset<double>( "/diagnostics/time_s" );
        if ( ts.empty() )
            return line + ": starting\n";
        t = ts.back();
    }
    catch ( const IoError& )
    {
        return line + ": running\n";
    }
    if ( r.first_t < 0 || t < r.first_t )
    {
        r.first_t = t;
        r.first_wall = wall_now;
    }
    char buf[200];
    std::snprintf( buf, sizeof buf, ": t = %.6g of %.6g s", t, t_end );
    line += buf;
    const double rate = wall_now > r.first_wall ? ( t - r.first_t ) / ( wall_now - r.first_wall ) : 0.0;
    if ( rate > 0 && t < t_end )
    {
        const double eta = ( t_end - t ) / rate;
        if ( eta < 120 )
            std::snprintf( buf, sizeof buf, ", ETA %.0f s", eta );
        else if ( eta < 7200 )
            std::snprintf( buf, sizeof buf, ", ETA %.1f min", eta / 60 );
        else
            std::snprintf( buf, sizeof buf, ", ETA %.1f h", eta / 3600 );
        line += buf;
        if ( r.job.kind == JobKind::SpinUp )
            line += " (sooner if it disrupts)";
    }
    return line + "\n";
}

// How a job is started: its threads, and for runs (spin-ups, holds) its MPI ranks and launcher.
struct JobLaunch
{
    int threads = 1, ranks = 1;
    std::string launcher; // words before the rank count, e.g. "mpirun --bind-to none -np"
};

std::vector<std::string> jobArgs( const StudyJob& job, const std::string& exe, const JobLaunch& l )
{
    std::vector<std::string> args;
    if ( l.ranks > 1 && job.kind != JobKind::Pile ) // (a pile is built by one process)
    {
        std::istringstream words( l.launcher.empty() ? "mpirun --bind-to none -np" : l.launcher );
        for ( std::string w; words >> w; )
            args.push_back( w );
        args.push_back( std::to_string( l.ranks ) );
    }
    args.push_back( exe );
    args.insert( args.end(), job.args.begin(), job.args.end() );
    args.push_back( "--kokkos-threads=" + std::to_string( l.threads ) );
    return args;
}

pid_t spawnJob( const StudyJob& job, const std::string& exe, const JobLaunch& launch )
{
    const std::vector<std::string> args = jobArgs( job, exe, launch );
    const int threads = launch.threads;
    const std::string log = ( fs::path( job.dir ) / "log.txt" ).string();
    const cpu_set_t cpus = processCpus(); // (read before the fork: the child only sets it)
    const pid_t pid = fork();
    if ( pid < 0 )
        throw IoError( std::string( "study: cannot start a job process: " ) + std::strerror( errno ) );
    if ( pid == 0 )
    {
        const int fd = open( log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644 );
        if ( fd >= 0 )
        {
            dup2( fd, 1 );
            dup2( fd, 2 );
            close( fd );
        }
        // Each job its own threads, unpinned (two pinned jobs would share the first cores), on all
        // the study's CPUs (under OMP_PROC_BIND this process's thread is bound to one of them).
        setenv( "OMP_NUM_THREADS", std::to_string( threads ).c_str(), 1 );
        setenv( "OMP_PROC_BIND", "false", 1 );
        allowCpus( cpus );
        std::vector<char*> argv;
        for ( auto& a : args )
            argv.push_back( const_cast<char*>( a.c_str() ) );
        argv.push_back( nullptr );
        std::fprintf( stderr, "rubble study: %s\n", job.id.c_str() );
        execvp( args[0].c_str(), argv.data() );
        std::fprintf( stderr, "rubble study: cannot execute '%s': %s\n", args[0].c_str(), std::strerror( errno ) );
        _exit( 127 );
    }
    return pid;
}

std::string commandLine( const StudyJob& job, const std::string& exe, const JobLaunch& launch )
{
    std::string s;
    for ( const auto& a : jobArgs( job, exe, launch ) )
        s += ( s.empty() ? "" : " " ) + a;
    return s;
}
} // namespace

namespace
{
// The job loop of one study process: up to `slots` child processes, started as their inputs are
// ready (the plan is refreshed from disk after every job), reported as they finish, stopped with
// SIGTERM (each writes a checkpoint) when the study is interrupted.
class JobScheduler
{
  public:
    JobScheduler( const StudyRunOptions& o, StudyPlan& plan, int slots, const JobLaunch& launch, std::ostream& out )
        : _o( o ), _plan( plan ), _slots( slots ), _launch( launch ), _out( out ),
          _t0( std::chrono::steady_clock::now() )
    {
    }

    // Runs until no job is ready or running; false when a stop signal ended it.
    bool run()
    {
        bool replan = true; // look for ready jobs (at the start, after each job)
        bool stop_sent = false;
        for ( ;; )
        {
            if ( !StopSignals::stopRequested() && replan )
            {
                replan = false;
                startReadyJobs();
            }
            if ( _running.empty() )
                break;
            int ws = 0;
            const pid_t pid = waitpid( -1, &ws, WNOHANG );
            if ( StopSignals::stopRequested() && !stop_sent )
            {
                for ( const auto& r : _running )
                    kill( r.first, SIGTERM ); // each child writes a checkpoint and stops
                stop_sent = true;
            }
            if ( pid == 0 || ( pid < 0 && errno == EINTR ) )
            {
                reportProgress();
                usleep( 200000 );
                continue;
            }
            if ( pid < 0 )
                break;
            auto it = _running.find( pid );
            if ( it == _running.end() )
                continue;
            replan = true;
            const Running r = it->second;
            _running.erase( it );
            finished( r, ws );
        }
        return !StopSignals::stopRequested();
    }

    int jobsFinished() const { return _finished; }
    std::size_t jobsFailed() const { return _failed.size(); }
    double elapsed() const { return since( _t0 ); }

    static bool selectable( const StudyRunOptions& o, const StudyJob& j )
    {
        return !o.piles_only || j.kind == JobKind::Pile;
    }

  private:
    static double since( std::chrono::steady_clock::time_point a )
    {
        return std::chrono::duration<double>( std::chrono::steady_clock::now() - a ).count();
    }

    void startReadyJobs()
    {
        _plan.refresh( _o.only );
        for ( const auto& j : _plan.ready() )
        {
            if ( int( _running.size() ) >= _slots )
                break;
            if ( !selectable( _o, j ) || _failed.count( j.id ) ||
                 std::any_of( _running.begin(), _running.end(),
                              [&]( const auto& r ) { return r.second.job.id == j.id; } ) )
                continue;
            prepareJob( j );
            const pid_t pid = spawnJob( j, _o.executable, _launch );
            Running run;
            run.job = j;
            run.start = std::chrono::steady_clock::now();
            if ( j.kind != JobKind::Pile )
                run.t_end = RunParams::fromConfig( Config::fromString( j.config_toml, j.id ) ).t_end_s;
            _running[pid] = run;
            _out << "[" << static_cast<long>( elapsed() ) << " s] start " << j.id << " (" << jobKindName( j.kind )
                 << ")   log: " << ( fs::path( j.dir ) / "log.txt" ).string() << "\n";
            _out.flush();
        }
    }

    // Nothing finished: a progress report of the running jobs every status_interval_s.
    void reportProgress()
    {
        const double now = elapsed();
        if ( !( _o.status_interval_s > 0 && now - _last_status >= _o.status_interval_s &&
                !StopSignals::stopRequested() ) )
            return;
        _out << "[" << static_cast<long>( now ) << " s] " << _finished << " job(s) done; running:\n";
        for ( auto& r : _running )
            _out << progressLine( r.second, now );
        for ( const auto& c : _plan.results() )
            if ( c.tc3_status == "searching" )
                _out << "  " << c.name << " T_c3 search: " << c.search_state << "\n";
        _out.flush();
        _last_status = now;
    }

    void finished( const Running& r, int ws )
    {
        const bool ok = WIFEXITED( ws ) && WEXITSTATUS( ws ) == 0;
        const double wall = since( r.start );
        char line[160];
        if ( ok ) // (also while stopping: a run that exits 0 has finished)
        {
            markJobDone( r.job );
            ++_finished;
            std::snprintf( line, sizeof line, "done in %.1f s", wall );
        }
        else if ( StopSignals::stopRequested() )
            std::snprintf( line, sizeof line, "interrupted after %.1f s (resumes from its checkpoint)", wall );
        else
        {
            _failed.insert( r.job.id );
            if ( WIFEXITED( ws ) )
                std::snprintf( line, sizeof line, "FAILED (exit %d) after %.1f s", WEXITSTATUS( ws ), wall );
            else
                std::snprintf( line, sizeof line, "FAILED (signal %d) after %.1f s", WTERMSIG( ws ), wall );
        }
        _out << "[" << static_cast<long>( elapsed() ) << " s] " << r.job.id << ": " << line;
        if ( !ok )
            _out << "   see " << ( fs::path( r.job.dir ) / "log.txt" ).string();
        _out << "\n";
        _out.flush();
    }

    const StudyRunOptions& _o;
    StudyPlan& _plan;
    const int _slots;
    const JobLaunch _launch;
    std::ostream& _out;
    const std::chrono::steady_clock::time_point _t0;
    std::map<pid_t, Running> _running;
    std::set<std::string> _failed;
    int _finished = 0;
    double _last_status = 0;
};
} // namespace

int runStudy( const StudySpec& spec, const StudyRunOptions& o, std::ostream& out )
{
    // Never more job threads than cores (issue 18 item 7: a thread that waits for a core stalls
    // every parallel region of its run). Batch scripts (emitBatchScripts) keep the study's numbers.
    const int cores = usableCores();
    const int asked_slots = o.parallel_jobs > 0 ? o.parallel_jobs : spec.parallel_jobs;
    const int asked_threads = o.threads_per_job > 0 ? o.threads_per_job : spec.threads_per_job;
    const int ranks = o.ranks_per_job > 0 ? o.ranks_per_job : spec.ranks_per_job;
    const int threads = std::min( asked_threads, std::max( 1, cores / ranks ) );
    const int slots = jobSlotsThatFit( asked_slots, threads * ranks, cores );
    if ( threads != asked_threads || slots != asked_slots )
        out << "study " << spec.name << ": " << asked_slots << " job(s) of " << ranks << " rank(s) x " << asked_threads
            << " thread(s) would need " << asked_slots * ranks * asked_threads
            << " cores; this machine lets rubble use " << cores << ": running " << slots << " job(s) of " << threads
            << " thread(s)\n";
    const JobLaunch launch{ threads, ranks, o.mpi_launcher };
    StudyPlan plan( spec );
    fs::create_directories( spec.dir );
    if ( o.dry_run || o.tabulate_only )
    {
        plan.refresh( o.only );
        if ( o.dry_run )
        {
            out << "study " << spec.name << " (" << spec.cases.size() << " cases, " << slots << " job(s) of " << threads
                << " thread(s) side by side): jobs that would start now:\n";
            for ( const auto& j : plan.ready() )
                if ( JobScheduler::selectable( o, j ) )
                    out << "  " << j.id << " (" << jobKindName( j.kind )
                        << "): " << commandLine( j, o.executable, launch ) << "\n";
            return 0;
        }
        out << writeStudyTables( spec, plan.results(), o.only.empty() );
        return 0;
    }

    const FolderLock lock( spec.dir, "rubble study" ); // one study process per study folder
    out << "study " << spec.name << ": " << ( o.only.empty() ? spec.cases.size() : o.only.size() ) << " case(s) in "
        << spec.dir << "/, up to " << slots << " job(s) of " << threads << " thread(s) side by side"
        << ( spec.rows_first ? "; order = rows (a spun-up case's holds before the next spin-up)" : "" ) << "\n";
    if ( spec.search_tc3 && slots < spec.parallel_jobs )
        out << "study " << spec.name << ": note: each T_c3 search round holds " << spec.parallel_jobs
            << " marks (study.parallel_jobs, so that -j does not change which marks are held); with " << slots
            << " job slot(s) they run one after another (the same holds and table as with " << spec.parallel_jobs
            << " slots, in more wall time). --set study.parallel_jobs=" << slots
            << " makes every round as wide as the slots (other marks, the same T_c3 where the verdicts are "
               "monotone)\n";
    out.flush();
    JobScheduler jobs( o, plan, slots, launch, out );
    bool completed = false;
    {
        const StopSignals signals( StopSignals::BlockingCalls::Interrupt );
        completed = jobs.run();
    }
    if ( !completed )
    {
        out << "study interrupted after " << static_cast<long>( jobs.elapsed() ) << " s (" << jobs.jobsFinished()
            << " job(s) finished): run the same command again to resume\n";
        return 130;
    }
    int status = 0;
    plan.refresh( o.only );
    if ( jobs.jobsFailed() > 0 )
    {
        out << "study stopped: " << jobs.jobsFailed() << " job(s) failed (their logs name the reason); rerun the same "
            << "command after fixing them to resume, finished jobs are kept\n";
        status = 4;
    }
    if ( o.piles_only )
    {
        out << "piles done (" << jobs.jobsFinished() << " job(s) run now)\n";
        return status;
    }
    // (A --case run prints its rows only: the study's files hold every case, written by a full run.)
    out << writeStudyTables( spec, plan.results(), o.only.empty() );
    if ( status == 0 && !plan.complete() )
        status = 4;
    return status;
}

std::string emitBatchScripts( const StudySpec& spec, const StudyRunOptions& o )
{
    const int threads = o.threads_per_job > 0 ? o.threads_per_job : spec.threads_per_job;
    const int ranks = o.ranks_per_job > 0 ? o.ranks_per_job : spec.ranks_per_job;
    const fs::path dir = fs::absolute( fs::path( spec.dir ) / "batch" );
    fs::create_directories( dir );
    const std::string exe = fs::absolute( o.executable ).string(), study = fs::absolute( o.study_file ).string(),
                      cwd = fs::current_path().string();
    auto header = [&]( const std::string& job, const std::string& extra )
    {
        std::string h = "#!/bin/bash\n#SBATCH --job-name=rubble-" + spec.name + "-" + job +
                        "\n#SBATCH --cpus-per-task=" + std::to_string( threads ) +
                        ( ranks > 1 ? "\n#SBATCH --ntasks=" + std::to_string( ranks ) : std::string() ) +
                        "\n#SBATCH --output=" + ( dir / ( job + "-%A_%a.out" ) ).string() + "\n" + extra;
        for ( const auto& l : spec.batch_header )
            h += l + "\n";
        return h + "# written by `rubble study " + o.study_file + " --emit-batch`; relative paths are read from:\ncd " +
               cwd + "\n";
    };
    std::string names;
    for ( const auto& c : spec.cases )
        names += " " + c.name;
    // The study as this command line gave it: its --set and --dir in every script.
    auto quoted = []( const std::string& s )
    {
        std::string q = "'";
        for ( char ch : s )
            q += ch == '\'' ? std::string( "'\\''" ) : std::string( 1, ch );
        return q + "'";
    };
    std::string same = " study " + study;
    for ( const auto& a : spec.command_line.sets )
        same += " --set " + quoted( a );
    if ( !spec.command_line.dir.empty() )
        same += " --dir " + quoted( fs::absolute( spec.command_line.dir ).string() );
    // Runs on several ranks start with srun inside the allocation (one task per rank).
    const std::string ranked =
        ranks > 1 ? " --ranks-per-job " + std::to_string( ranks ) + " --mpi-launcher 'srun --cpu-bind=none --ntasks'"
                  : std::string();
    const std::string run =
        exe + same + " --threads-per-job \"${SLURM_CPUS_PER_TASK:-" + std::to_string( threads ) + "}\"" + ranked;
    writeTextFileAtomic( ( dir / "piles.sbatch" ).string(),
                         header( "piles", "" ) +
                             "# 1. every pile of the study (cases that share [build] keys share one)\n" + run +
                             " --piles-only --parallel-jobs 1\n" );
    writeTextFileAtomic( ( dir / "cases.sbatch" ).string(),
                         header( "cases", "#SBATCH --array=0-" + std::to_string( spec.cases.size() - 1 ) + "\n" ) +
                             "# 2. one array task per case: its spin-up, then its T_c3 holds one after another\n"
                             "cases=(" +
                             names + " )\n" + run + " --parallel-jobs 1 --case \"${cases[$SLURM_ARRAY_TASK_ID]}\"\n" );
    writeTextFileAtomic( ( dir / "tables.sbatch" ).string(), header( "tables", "" ) +
                                                                 "# 3. the tables and fits from the finished jobs\n" +
                                                                 exe + same + " --tabulate\n" );
    const std::string submit = ( dir / "submit.sh" ).string();
    writeTextFileAtomic( submit, "#!/bin/bash\n# Submits the study as three dependent Slurm jobs.\nset -e\ncd " +
                                     dir.string() +
                                     "\np=$(sbatch --parsable piles.sbatch)\n"
                                     "c=$(sbatch --parsable --dependency=afterok:$p cases.sbatch)\n"
                                     "sbatch --dependency=afterany:$c tables.sbatch\n" );
    fs::permissions( submit, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add );
    return submit;
}
} // namespace rubble
