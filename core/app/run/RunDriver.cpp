#include "RunDriver.hpp"

#include "DiagnosticsTable.hpp"
#include "ForceField.hpp"
#include "ForceFieldParams.hpp"
#include "GranularDiagnostics.hpp"
#include "InitialConditions.hpp"
#include "RankDomain.hpp"
#include "RunFolder.hpp"
#include "RunHealth.hpp"
#include "RunOutputs.hpp"
#include "RunParams.hpp"
#include "RunSchedule.hpp"
#include "SpinBranches.hpp"
#include "SpinController.hpp"
#include "SpinParams.hpp"

#include "analysis/PrincipalAxes.hpp"
#include "analysis/VoronoiCells.hpp"
#include "core/Comm.hpp"
#include "core/Error.hpp"
#include "core/FolderLock.hpp"
#include "core/Hdf5File.hpp"
#include "core/PhaseTimers.hpp"
#include "core/Progress.hpp"
#include "core/Random.hpp"
#include "core/Snapshot.hpp"
#include "core/StopSignals.hpp"
#include "core/TimeSeries.hpp"
#include "core/Units.hpp"
#include "kernels/Leapfrog.hpp"
#include "kernels/Reductions.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

namespace fs = std::filesystem;

namespace rubble
{
namespace
{

using Exec = Kokkos::DefaultExecutionSpace;
using Mem = Exec::memory_space;
using DeviceState = ParticleState<Mem>;

// Only rank 0 locks and writes the run's folder (docs/parallel.md); the other ranks keep the same
// books without touching it.
std::unique_ptr<FolderLock> lockIfWriter( const std::string& dir )
{
    return Comm::world().writes() ? std::make_unique<FolderLock>( dir, "rubble run" ) : nullptr;
}

class Simulation
{
  public:
    Simulation( const Config& config, const RunOptions& options )
        : _config( config ), _spin_params( SpinParams::fromConfig( config ) ),
          _run_params( RunParams::fromConfig( config ) ), _analysis_params( AnalysisParams::fromConfig( config ) ),
          _output_params( OutputParams::fromConfig( config ) ), _options( options ), _dir( _output_params.dir ),
          _rng( _run_params.seed ), _lock( lockIfWriter( _dir ) ), _outputs( _dir ),
          _table( ( fs::path( _dir ) / "diagnostics.h5" ).string(), diagnosticColumns(), config.resolvedToml() ),
          _branches( config, _dir, options.quiet )
    {
        // (_lock has created the folder.)
        if ( _comm.writes() )
            removeStaleTemporaries( _dir );
        // The analysis runs with the diagnostics rows (writeDiagnostics): a shorter interval than
        // theirs has no effect, which a convergence check by the analysis interval must not miss.
        if ( _comm.writes() && _analysis_params.enabled && _analysis_params.interval_s > 0 &&
             _analysis_params.interval_s < _output_params.diagnostics_interval_s * ( 1 - 1e-12 ) )
            std::fprintf( stderr,
                          "rubble: note: analysis.interval_s = %.6g s is shorter than output.diagnostics_interval_s = "
                          "%.6g s: the analysis runs at the diagnostics rows, so every %.6g s (set "
                          "output.diagnostics_interval_s <= %.6g s for more passes)\n",
                          _analysis_params.interval_s, _output_params.diagnostics_interval_s,
                          _output_params.diagnostics_interval_s, _analysis_params.interval_s );
        const ForceFieldParams fp = ForceFieldParams::fromConfig( config );
        _domain_decomposed = _comm.parallel() && fp.contact.rank_decomposition == "domain";
        if ( _domain_decomposed )
            checkDomainModel( config, fp );
        if ( !options.restart_path.empty() )
            restartFrom( options.restart_path );
        else if ( options.resume_latest && !latestCheckpoint( _dir ).empty() )
            resumeNewestReadable();
        else
            startFresh();
        double max_distance = _output_params.safety_max_distance_m;
        if ( max_distance == 0.0 )
            max_distance = 1000.0 * std::max( _initial_extent, 1.0 );
        _health = std::make_unique<RunHealth>( config, _r_min, max_distance );
        _comm.barrier(); // every rank has read what it needed before rank 0 writes
    }

    RunSummary run()
    {
        const double t_end = _run_params.t_end_s;
        const std::uint64_t max_steps = _run_params.max_steps;
        const double after_disruption = _spin_params.stop_after_disruption_s;
        Progress progress( _time, t_end, _output_params.progress_interval_wall_s );
        OutputSchedule schedule( _output_params, _time );
        const std::uint64_t first_step = _step;
        RunSummary summary;
        const double eps = 1e-9 * _dt;
        {
            const StopSignals signals;
            if ( _step == 0 && !_resumed )
            {
                writeDiagnostics();
                writeSnapshotFile();
            }
            // (A run resumed after its disruption stop ends where it stopped.)
            auto disruptionStop = [&]
            {
                return _spin && _spin->disrupted() && after_disruption > 0 &&
                       _time >= _spin->disruptionTime() + after_disruption - eps;
            };
            _forces->setTimers( &_timers );
            const auto loop_start = std::chrono::steady_clock::now();
            const std::size_t builds_start = _forces->contactStats() ? _forces->contactStats()->builds : 0;
            while ( _time < t_end - eps && ( max_steps == 0 || _step - first_step < max_steps ) && !disruptionStop() )
            {
                // The last step is shortened to end exactly at t_end (KDK with a variable step stays
                // second order); the nominal dt is what checkpoints store.
                const double t_before = _time;
                step( std::min( _dt, t_end - _time ) );
                if ( const double at = _forces->stiffnessCalibrationTime();
                     at > 0 && t_before < at - eps && _time >= at - eps )
                    calibrateStiffness( at );
                {
                    const ScopedPhase timed( &_timers, Phase::HealthChecks );
                    checkHealth( _step - first_step == 1 || _step % RunHealth::kScanSteps == 0 );
                }
                if ( schedule.diagnosticsDue( _time, eps ) )
                {
                    const ScopedPhase timed( &_timers, Phase::Analysis );
                    writeDiagnostics();
                }
                const ScopedPhase output( &_timers, Phase::Output );
                if ( schedule.snapshotDue( _time, eps ) )
                    writeSnapshotFile();
                // A decision that reads the clock or a signal is taken by every rank at once: a
                // checkpoint when rank 0's clock says so, a stop when any rank got the signal.
                bool due[2] = { _comm.writes() && schedule.checkpointDue( _time, eps, progress.elapsedWall() ),
                                StopSignals::stopRequested() };
                _comm.anyOf( due, 2 );
                if ( due[0] )
                {
                    writeCheckpoint();
                    schedule.checkpointWritten( progress.elapsedWall() );
                }
                if ( !_options.quiet )
                    progress.update( _step, _time, particleCount() );
                if ( due[1] )
                {
                    summary.interrupted = true;
                    break;
                }
                if ( disruptionStop() )
                {
                    std::fprintf( stderr,
                                  "rubble: ending the run %.6g s after the disruption (spin.stop_after_disruption_s)\n",
                                  after_disruption );
                    break;
                }
            }
            summary.loop_s = std::chrono::duration<double>( std::chrono::steady_clock::now() - loop_start ).count();
            if ( _forces->contactStats() )
                summary.list_builds = _forces->contactStats()->builds - builds_start;
            _forces->setTimers( nullptr );
        }
        applyPendingKick(); // (the state at the end of the run, written or not)
        summary.steps = _step - first_step;

        // Close with a complete set: diagnostics, snapshot and checkpoint of the final state. A run
        // stopped by a signal adds no diagnostics row off the grid, so that once resumed its time
        // series is the uninterrupted run's row for row (issue 15 item 14).
        if ( !summary.interrupted && ( _table.rows() == 0 || _table.row( _table.rows() - 1 )[1] != double( _step ) ) )
            writeDiagnostics( /*scheduled=*/false );
        if ( !_outputs.snapshotAt( _step ) )
            writeSnapshotFile();
        if ( !_outputs.checkpointAt( _step ) )
            writeCheckpoint();
        _comm.barrier(); // the files are complete when any rank returns
        if ( !_options.quiet )
            progress.update( _step, _time, particleCount(), true );
        if ( !_options.quiet && summary.steps > 0 )
            printTiming( summary );
        summary.final_step = _step;
        summary.final_time_s = _time;
        summary.wall_s = progress.elapsedWall();
        summary.output_dir = _dir;
        summary.last_snapshot = _outputs.lastSnapshot();
        summary.last_checkpoint = _outputs.lastCheckpoint();
        summary.diagnostics = ( fs::path( _dir ) / "diagnostics.h5" ).string();
        summary.collection = ( fs::path( _dir ) / "snapshots.xmf" ).string();
        return summary;
    }

  private:
    // The loop's time by phase, like LAMMPS's breakdown (the final writes after the loop excluded).
    void printTiming( const RunSummary& s ) const
    {
        const double n = static_cast<double>( particleCount() );
        const std::string on = _comm.parallel() ? std::to_string( _comm.size() ) + " rank(s) x " +
                                                      std::to_string( Exec().concurrency() ) + " thread(s)"
                                                : std::to_string( Exec().concurrency() ) + " thread(s)";
        std::fprintf( stderr,
                      "rubble: Loop time of %.6g s on %s for %llu steps with %.0f particles: %.4g "
                      "particle-steps/s\n%s",
                      s.loop_s, on.c_str(), static_cast<unsigned long long>( s.steps ), n,
                      s.loop_s > 0 ? n * double( s.steps ) / s.loop_s : 0.0, _timers.report( s.loop_s ).c_str() );
        if ( _domain )
            std::fprintf( stderr,
                          "  domain decomposition: %zu halo plans, %zu partition cuts; this rank holds %llu own "
                          "particles and %llu ghosts; all ranks' ghosts %zu (%.3g per particle), at most %zu on one\n",
                          _domain->plans(), _domain->recuts(), static_cast<unsigned long long>( _state.numOwned() ),
                          static_cast<unsigned long long>( _state.numGhost() ), _domain->ghostsTotal(),
                          double( _domain->ghostsTotal() ) / double( std::max<Index>( _domain->total(), 1 ) ),
                          _domain->ghostsMax() );
        if ( const auto* c = _forces->contactStats() )
            std::fprintf( stderr,
                          "  neighbour-list builds: %llu (one per %.4g steps; %zu flyers at the last); %zu pair "
                          "slots, %zu touching\n",
                          static_cast<unsigned long long>( s.list_builds ),
                          s.list_builds > 0 ? double( s.steps ) / double( s.list_builds ) : double( s.steps ),
                          c->flyers, c->candidate_pairs, c->pair_contacts );
    }

    void startFresh()
    {
        HostState host = makeInitialState( _config, _rng );
        _state = copyState<Mem>( host );
        host = hostState( _state ); // (on a host backend: the state itself, not a second copy at the first list build)
        makeForces( host );
        const double dt_user = _run_params.dt_s;
        std::string reason = "run.dt_s";
        _dt = dt_user > 0 ? dt_user : _forces->suggestedTimeStep( host, reason );
        std::fprintf( stderr, "rubble: time step %.6g s (%s)\n", _dt, reason.c_str() );
        checkFreshTimeStep( _config, _dt, reason );
        announceGravityRefresh();
        makeModules( host );
        if ( _spin )
            _spin->apply( _state, _time, 0.0 ); // on the path from the first step
        if ( _domain_decomposed )
        {
            enterDomain( host );
            _forces->compute( _state.withGhostsAsOwned(), _time, 0.0, 0 );
            _domain->refreshGhosts( _state );
        }
        else
            _forces->compute( _state, _time, 0.0, 0 );
        _initial_extent = computePrincipalAxes( host ).extent[0];
        if ( _comm.writes() )
            clearEarlierRun( _dir, _options.overwrite, _options.resume_latest );
    }

    void announceGravityRefresh()
    {
        const std::string line = _forces->setTimeStep( _dt );
        if ( !line.empty() )
            std::fprintf( stderr, "rubble: %s\n", line.c_str() );
    }

    void makeForces( const HostState& host )
    {
        std::string log;
        _forces = std::make_unique<ForceField>( _config, host, log );
        if ( !log.empty() )
            std::fprintf( stderr, "rubble: %s\n", log.c_str() );
        if ( _forces->contactStats() )
            _r_min = minRadius( host );
    }

    void makeModules( const HostState& host )
    {
        if ( _spin_params.enabled )
            _spin = std::make_unique<SpinController>( _config, host );
        if ( _analysis_params.enabled && _forces->hasContacts() )
            _granular = std::make_unique<GranularDiagnostics>( _config, pileShapeOf( _config ), host );
        _forces->keepPairForces( _granular != nullptr ); // (its stresses read them)
    }

    static double minRadius( const HostState& h )
    {
        double r = INFINITY;
        for ( Index i = 0; i < h.numOwned(); ++i )
            r = std::min( r, h.radius( i ) );
        return r;
    }

    // --resume: the newest readable checkpoint (resumeFromNewestReadable, RunFolder).
    void resumeNewestReadable()
    {
        resumeFromNewestReadable( _dir, [&]( const std::string& path ) { restartFrom( path ); } );
    }

    void restartFrom( const std::string& path )
    {
        SnapshotData data = readCheckpointToResume( path, _config.resolvedToml() );
        _state = copyState<Mem>( data.particles );
        makeForces( data.particles );
        _time = data.meta.time_s;
        _step = data.meta.step;
        // The checkpoint's time step, unless run.dt_s is given: a hold branched with another dt (the
        // time-step convergence check of docs/spinup.md) or a resumed run of such a hold.
        _dt = data.meta.dt_s;
        const double dt_user = _run_params.dt_s;
        if ( dt_user > 0 && dt_user != _dt )
        {
            std::fprintf( stderr, "rubble: note: time step %.9g s from run.dt_s (the checkpoint's is %.9g s)\n",
                          dt_user, _dt );
            _dt = dt_user;
        }
        checkStepBudget( _config, _run_params.t_end_s - _time, _dt, dt_user > 0 ? "run.dt_s" : "the checkpoint's" );
        announceGravityRefresh(); // (before the restore: a kept field is read when gravity is not refreshed every step)
        _rng.setState( data.checkpoint.rng_state );
        _resumed = true;
        // Forces and torques of the last step come from the file (not recomputed), and the contact
        // history and kept gravity from /checkpoint: bitwise resume.
        _forces->restoreFrom( data.checkpoint, _state, path );
        if ( _domain_decomposed )
            enterDomain( data.particles ); // (the history imported above seeds every rank's first build)
        makeModules( data.particles );
        if ( _spin )
            _spin->restoreFrom( data.checkpoint, data.particles );
        if ( _spin && _domain )
            _spin->setDomain( _comm, _domain->fileOrder(), _state.numOwned() );
        _checkpoint_extra.modules = data.checkpoint.modules;
        _initial_extent = computePrincipalAxes( data.particles ).extent[0];
        _table.resumeFrom( _time );
        if ( _comm.writes() )
            _branches.dropAfter( _time );
        const double every = _analysis_params.interval_s;
        _last_analysis_slot = every > 0 ? std::floor( _time / every + 1e-9 ) : -1.0;
        // Rank 0 removes the snapshots after the checkpoint first; the others then list the same.
        if ( _comm.writes() )
            _outputs.resumeAt( _step );
        _comm.barrier();
        if ( !_comm.writes() )
            _outputs.resumeAt( _step );
        std::fprintf( stderr, "rubble: resuming from '%s' at step %llu, t = %.9g s\n", path.c_str(),
                      static_cast<unsigned long long>( _step ), _time );
    }

    void step( double h )
    {
        // Integration = the whole leapfrog step less the force phases timed inside it.
        if ( _domain )
        {
            const ScopedPhase timed( &_timers, Phase::RankExchange );
            replanDomainIfDue( h );
        }
        const double inside_before = forcePhaseSeconds();
        const auto start = std::chrono::steady_clock::now();
        // kernels/Leapfrog.hpp's kick-drift-kick, the first kick and the drift fused with the force
        // set-up (ForceField::kickDriftAndCompute): the same bits as leapfrogStep with compute().
        _time += h;
        // (A domain-decomposed rank advances its ghosts' first half-step as their owners do, then
        // takes their rows from the owners: RankDomain.)
        const double pending = _pending_kick;
        _pending_kick = 0.0;
        _forces->kickDriftAndCompute( _domain ? _state.withGhostsAsOwned() : _state, _time, h, _step + 1, pending );
        // The closing kick(h/2): left pending for the next step's first pass where nothing reads the
        // velocities in between (no spin control, no rank domain; wholeState() applies it for every
        // reader); the same bits either way. The health scan between reads x, f and v at the half
        // step, which is finite where v is.
        if ( _spin || _domain )
            _forces->kick( _state, 0.5 * h );
        else
            _pending_kick = 0.5 * h;
        stateChanged();
        Kokkos::fence();
        const double whole = std::chrono::duration<double>( std::chrono::steady_clock::now() - start ).count();
        _timers.add( Phase::Integration, whole - ( forcePhaseSeconds() - inside_before ) );
        ++_step;
        if ( _spin )
        {
            const ScopedPhase timed( &_timers, Phase::SpinControl );
            _spin->apply( _state, _time, h );
        }
        if ( _domain )
        {
            // (The ghosts' rows after the owners' whole step, spin control included.)
            const ScopedPhase timed( &_timers, Phase::RankExchange );
            _domain->refreshGhosts( _state );
            ++_steps_since_plan;
        }
        stateChanged();
        if ( _spin )
        {
            const ScopedPhase timed( &_timers, Phase::SpinControl );
            _branches.afterStep( *_spin, _time - h, _time, _step,
                                 [&]( const std::string& path )
                                 {
                                     checkHealth();
                                     const HostState host = hostState( wholeState() );
                                     saveModules( host );
                                     if ( _comm.writes() )
                                         writeSnapshot( path, host, metadata(), &_checkpoint_extra );
                                     releaseHistory();
                                 } );
        }
    }

    // contact.calibrate_stiffness_at_s, on the step that reaches it (a run resumed after it does not
    // calibrate again: the checkpoint holds the raised k_N and time step). The overlap it reads is
    // the largest of the diagnostics rows from half that time on and of this step (a settled pile
    // still breathes; the rows are the run's own and survive a restart, so a resumed run reads what
    // an uninterrupted one does).
    void calibrateStiffness( double at_s )
    {
        const ContactStats* stats = _forces->contactStats();
        if ( !stats || !( stats->r_min > 0 ) )
            return;
        double overlap = stats->max_overlap / stats->r_min;
        const std::size_t t_col = _table.columnIndex( "time_s" ), o_col = _table.columnIndex( "max_overlap_over_rmin" );
        if ( t_col < _table.columns().size() && o_col < _table.columns().size() )
            for ( std::size_t r = 0; r < _table.rows(); ++r )
                if ( _table.row( r )[t_col] >= 0.5 * at_s - 1e-9 * _dt && std::isfinite( _table.row( r )[o_col] ) )
                    overlap = std::max( overlap, _table.row( r )[o_col] );
        const double k_before = _forces->kN(), dt_before = _dt;
        const double factor = _forces->calibrateStiffness( overlap );
        if ( !( factor > 1.0 ) )
        {
            std::fprintf(
                stderr,
                "rubble: t = %.6g s (contact.calibrate_stiffness_at_s): the largest overlap since t = %.6g s, "
                "%.3g%% of the smallest radius, is within the %.3g%% target; k_N stays %.4g N/m\n",
                _time, 0.5 * at_s, 100 * overlap, 100 * _forces->overlapTarget(), k_before );
            return;
        }
        std::string reason;
        if ( _run_params.dt_s > 0 )
            std::fprintf( stderr,
                          "rubble: WARNING: run.dt_s fixes the time step: with k_N raised %.3g times a "
                          "collision has %.3g times fewer steps\n",
                          factor, std::sqrt( factor ) );
        else
            _dt = _forces->suggestedTimeStep( hostState( wholeState() ), reason );
        std::fprintf( stderr,
                      "rubble: t = %.6g s (contact.calibrate_stiffness_at_s): the largest overlap since t = %.6g s, "
                      "%.3g%% of the smallest radius, is %.3g times the %.3g%% target: k_N %.4g -> %.4g N/m, time "
                      "step %.6g -> %.6g s\n",
                      _time, 0.5 * at_s, 100 * overlap, factor, 100 * _forces->overlapTarget(), k_before, _forces->kN(),
                      dt_before, _dt );
        announceGravityRefresh();
    }

    double forcePhaseSeconds() const
    {
        return _timers.seconds( Phase::ContactLists ) + _timers.seconds( Phase::ContactForces ) +
               _timers.seconds( Phase::Gravity ) + _timers.seconds( Phase::RankExchange );
    }

    // scan_state: also scan the state (NaN, distance bound), once per step however many files the
    // step writes.
    void checkHealth( bool scan_state = true )
    {
        scan_state = scan_state && _scanned_step != _step;
        const RunHealth::Problem p = _health->check( _state, _forces->contactStats(), _forces->kN(), _step, _time,
                                                     scan_state, _domain ? &_comm : nullptr );
        if ( scan_state )
            _scanned_step = _step;
        if ( p.what.empty() )
            return;
        const HostState host = hostState( wholeState() );
        saveModules( host );
        const std::string failed = _outputs.writeFailedDump( host, metadata(), _checkpoint_extra );
        std::ostringstream os;
        os << "step " << _step << ", t = " << _time << " s: " << p.what << ". The state is in '" << failed << "'";
        if ( _outputs.anyCheckpoint() )
            os << "; the last good checkpoint is '" << _outputs.lastCheckpoint() << "'";
        os << ". Try a smaller run.dt_s" << ( p.overlap ? " or a stiffer contact.k_n_N_m." : "." );
        throw RunError( os.str() );
    }

    RunMetadata metadata() const { return { _time, _step, _dt, _config.resolvedToml() }; }

    // contact.rank_decomposition = "domain" (docs/parallel.md): what it does not cover yet is an error.
    static void checkDomainModel( const Config& config, const ForceFieldParams& fp )
    {
        std::string missing;
        if ( !fp.contact.enabled )
            missing += " contacts on (contact.enabled = true);";
        if ( !missing.empty() )
            throw InputError( config.sourceName() +
                              ": contact.rank_decomposition = \"domain\" decomposes by the contacts' halo; "
                              "it needs" +
                              missing + " or use contact.rank_decomposition = \"replicated\" for any model" );
    }

    // The whole model (every rank holds it, in file order) becomes this rank's particles and ghosts.
    void enterDomain( const HostState& all )
    {
        _domain = std::make_unique<RankDomain>( _comm, _forces->contactSkin( _r_min ), _forces->rankRebalance(),
                                                _forces->wallCount() == 0 );
        _state = _domain->distribute( all );
        _forces->setDomainShare( *_domain, _state.numOwned(), _state.size() );
        if ( _spin )
            _spin->setDomain( _comm, _domain->fileOrder(), _state.numOwned() );
        _steps_since_plan = 0;
        stateChanged();
    }

    // Before a step: a new halo (and partition) once the step's drift would take a particle half the
    // skin from the plan. Not on the first step after a plan (a restart's imported history must
    // seed the first list build before springs are read from the lists).
    void replanDomainIfDue( double h )
    {
        if ( _steps_since_plan == 0 || !_domain->replanDue( _state, h ) )
            return;
        const auto counts = _forces->localContactCount();
        const bool recut = _domain->recutDue( _state, counts );
        PairHistoryTable pairs;
        WallHistoryTable walls;
        if ( recut )
            _forces->exportHistory( pairs, walls );
        _state = _domain->replan( _state, counts, recut, pairs, walls );
        if ( recut )
            _forces->importHistory( pairs, walls );
        _forces->setDomainShare( *_domain, _state.numOwned(), _state.size() );
        if ( _spin )
            _spin->setDomain( _comm, _domain->fileOrder(), _state.numOwned() );
        _steps_since_plan = 0;
        stateChanged();
    }

    // Every particle, in the file order: the state itself, or in a domain-decomposed run every
    // rank's particles gathered (once per step, for the diagnostics, files and health dumps).
    const DeviceState& wholeState()
    {
        applyPendingKick();
        if ( !_domain )
            return _state;
        if ( !_whole_fresh )
        {
            _whole = copyState<Mem>( _domain->gather( _state ) );
            _whole_fresh = true;
        }
        return _whole;
    }
    // The last step's closing kick, where step() left it pending: the velocities at the step's end.
    void applyPendingKick()
    {
        if ( !( _pending_kick > 0.0 ) )
            return;
        _forces->kick( _state, _pending_kick );
        _pending_kick = 0.0;
    }
    void stateChanged()
    {
        if ( _whole_fresh )
            _whole = DeviceState();
        _whole_fresh = false;
    }
    Index particleCount() const { return _domain ? _domain->total() : _state.numOwned(); }

    // scheduled: a row of the diagnostics interval (the disruption test looks at these only, so a
    // run split by a restart decides as an uninterrupted one does).
    void writeDiagnostics( bool scheduled = true )
    {
        const DeviceState& whole = wholeState();
        const Moments mom = computeMoments( Exec(), whole );
        const double pe = _forces->potentialEnergy( whole );
        const StateHealth h = rubble::checkHealth( Exec(), whole, mom.centreOfMass() );
        const HostState host = hostState( whole );
        const PrincipalAxes ax = computePrincipalAxes( host );
        // Analysis passes at multiples of analysis.interval_s (a function of time: a restart keeps the schedule).
        const double every = _analysis_params.interval_s;
        const double slot = every > 0 ? std::floor( _time / every + 1e-9 ) : double( _table.rows() );
        const bool analyse =
            _granular && ( every <= 0 || !scheduled || _table.rows() == 0 || slot > _last_analysis_slot );
        GranularRow g;
        if ( analyse )
        {
            granularPass( host, g );
            _last_analysis_slot = slot;
        }
        if ( _spin && scheduled )
            _spin->observe( _time, host, g.eta_b, analyse ); // the disruption test (main body)
        DiagnosticsInput d;
        d.time_s = _time;
        d.step = _step;
        d.moments = mom;
        d.potential_energy_J = pe;
        d.max_distance_m = h.max_distance;
        d.axes = ax;
        d.contacts = _forces->contactStats();
        d.n_particles = whole.numOwned();
        d.r_min_m = _r_min;
        d.spin = _spin.get();
        d.granular = g;
        _table.append( diagnosticsRow( d ) );
        if ( _spin && _forces->kNAutomatic() && d.contacts )
            _health->noteOverlapAboveTarget( d.time_s, d.contacts->max_overlap, _forces->kN(),
                                             _spin_params.time_start_s );
        if ( _comm.writes() )
            _table.flush();
    }

    // The analysis pass of the current step, run once and shared by the diagnostics row and the
    // snapshot of that step (the state, the contacts and the controller change only with the step).
    const GranularFields& granularPass( const HostState& host, GranularRow& row )
    {
        if ( _granular_step != _step )
        {
            _granular_row = _granular->compute( host, *_forces, _spin.get(), &_granular_fields );
            _granular_step = _step;
            if ( !_resolution_warned )
            {
                // Once per run, at the first pass: a model too coarse for its eta_B and stresses.
                const std::string w = resolutionWarning( _granular_row.internal, _granular_row.rves );
                if ( !w.empty() )
                    std::fprintf( stderr, "rubble: WARNING: %s\n", w.c_str() );
                _resolution_warned = true;
            }
        }
        row = _granular_row;
        return _granular_fields;
    }

    void writeSnapshotFile()
    {
        checkHealth();
        const HostState host = hostState( wholeState() );
        GranularRow row;
        const GranularFields* fields = _granular ? &granularPass( host, row ) : nullptr;
        _outputs.writeSnapshot( host, metadata(),
                                [&]( Hdf5File& f )
                                {
                                    if ( fields )
                                        writeGranularFields( f, *fields, host );
                                } );
    }

    void saveModules( const HostState& host )
    {
        _checkpoint_extra.rng_state = _rng.state();
        _forces->saveTo( _checkpoint_extra );
        if ( _spin )
            _spin->saveTo( _checkpoint_extra, host );
    }

    void writeCheckpoint()
    {
        checkHealth();
        const HostState host = hostState( wholeState() );
        saveModules( host );
        _outputs.writeCheckpoint( host, metadata(), _checkpoint_extra );
        releaseHistory();
    }

    // The contact history handed to a checkpoint is written: free it (a new one is taken for the next).
    void releaseHistory()
    {
        _checkpoint_extra.contacts = PairHistoryTable();
        _checkpoint_extra.contact_blocks = PairHistoryBlocks();
        _checkpoint_extra.walls = WallHistoryTable();
    }

    std::unique_ptr<SpinController> _spin;
    std::unique_ptr<GranularDiagnostics> _granular;
    const Config& _config;
    const SpinParams _spin_params; // the spin.* keys, read once
    const RunParams _run_params;
    const AnalysisParams _analysis_params;
    const OutputParams _output_params;
    RunOptions _options;
    std::string _dir;
    Random _rng;
    const Comm& _comm = Comm::world();
    std::unique_ptr<FolderLock> _lock; // one run per output folder, from before the first file is touched
    RunOutputs _outputs;
    TimeSeriesTable _table;
    PhaseTimers _timers;
    SpinBranches _branches; // T_c3 branch checkpoints of a spin-up
    DeviceState _state;     // every particle, or a domain-decomposed rank's own and its ghosts
    std::unique_ptr<ForceField> _forces;
    bool _domain_decomposed = false;     // contact.rank_decomposition = "domain" on several ranks
    std::unique_ptr<RankDomain> _domain; // (from the first state on)
    std::uint64_t _steps_since_plan = 0;
    DeviceState _whole; // wholeState()'s gather of this step
    bool _whole_fresh = false;
    double _pending_kick = 0.0; // s: the last step's closing kick(dt/2), not yet applied (step())
    std::unique_ptr<RunHealth> _health;
    std::uint64_t _scanned_step = std::numeric_limits<std::uint64_t>::max(); // the step whose state was scanned last
    double _r_min = 1.0;
    bool _resolution_warned = false;
    double _last_analysis_slot = -1.0;
    GranularRow _granular_row;
    GranularFields _granular_fields;
    std::uint64_t _granular_step = ~std::uint64_t( 0 );
    CheckpointState _checkpoint_extra; // contact history and module state join here with their issues
    double _time = 0.0, _dt = 0.0, _initial_extent = 0.0;
    std::uint64_t _step = 0;
    bool _resumed = false;
};
} // namespace

RunSummary runSimulation( const Config& config, const RunOptions& options )
{
    Simulation sim( config, options );
    return sim.run();
}
} // namespace rubble
