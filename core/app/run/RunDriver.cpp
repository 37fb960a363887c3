#include "RunDriver.hpp"

#include "ForceField.hpp"
#include "GranularDiagnostics.hpp"
#include "InitialConditions.hpp"
#include "SpinController.hpp"

#include "analysis/PrincipalAxes.hpp"
#include "analysis/VoronoiCells.hpp"
#include "core/Error.hpp"
#include "core/FolderLock.hpp"
#include "core/Hdf5File.hpp"
#include "core/Progress.hpp"
#include "core/Random.hpp"
#include "core/Snapshot.hpp"
#include "core/TimeSeries.hpp"
#include "core/Units.hpp"
#include "kernels/Leapfrog.hpp"
#include "kernels/Reductions.hpp"

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

namespace fs = std::filesystem;

namespace rubble
{
namespace
{
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void onStopSignal( int sig ) { g_stop_signal = sig; }

using Exec = Kokkos::DefaultExecutionSpace;
using Mem = Exec::memory_space;
using DeviceState = ParticleState<Mem>;

std::string stepName( const std::string& dir, const char* prefix, std::uint64_t step )
{
    char buf[64];
    std::snprintf( buf, sizeof buf, "%s_%010llu.h5", prefix, static_cast<unsigned long long>( step ) );
    return ( fs::path( dir ) / buf ).string();
}

// Files "<prefix>_<step>.h5" in dir, sorted by step.
std::vector<std::pair<std::uint64_t, std::string>> stepFiles( const std::string& dir, const std::string& prefix )
{
    std::vector<std::pair<std::uint64_t, std::string>> out;
    std::error_code ec;
    if ( !fs::is_directory( dir, ec ) )
        return out;
    for ( const auto& e : fs::directory_iterator( dir ) )
    {
        const std::string name = e.path().filename().string();
        if ( name.rfind( prefix + "_", 0 ) != 0 || e.path().extension() != ".h5" )
            continue;
        const std::string digits = name.substr( prefix.size() + 1, name.size() - prefix.size() - 4 );
        if ( digits.empty() || digits.find_first_not_of( "0123456789" ) != std::string::npos )
            continue;
        out.emplace_back( std::stoull( digits ), e.path().string() );
    }
    std::sort( out.begin(), out.end() );
    return out;
}

// Keys whose values differ between two resolved configurations (for the restart warning).
std::vector<std::string> changedKeys( const std::string& a, const std::string& b )
{
    const auto la = resolvedKeyLines( a ), lb = resolvedKeyLines( b );
    std::vector<std::string> changed;
    for ( const auto& l : lb )
        if ( std::find( la.begin(), la.end(), l ) == la.end() )
            changed.push_back( l.substr( 0, l.find( " =" ) ) );
    return changed;
}

std::vector<TimeSeriesColumn> diagnosticColumns()
{
    return {
        { "time_s", "s", "simulated time" },
        { "step", "", "step number" },
        { "total_mass_kg", "kg", "total mass of the particles" },
        { "kinetic_energy_J", "J", "translational kinetic energy" },
        { "rotational_energy_J", "J", "rotational kinetic energy of the spheres" },
        { "potential_energy_J", "J", "gravitational potential energy" },
        { "total_energy_J", "J", "kinetic + rotational + potential" },
        { "momentum_x_kg_m_s", "kg m/s", "total linear momentum, x" },
        { "momentum_y_kg_m_s", "kg m/s", "total linear momentum, y" },
        { "momentum_z_kg_m_s", "kg m/s", "total linear momentum, z" },
        { "angular_momentum_x_kg_m2_s", "kg m^2/s", "total angular momentum about the origin, x" },
        { "angular_momentum_y_kg_m2_s", "kg m^2/s", "total angular momentum about the origin, y" },
        { "angular_momentum_z_kg_m2_s", "kg m^2/s", "total angular momentum about the origin, z" },
        { "a_m", "m", "largest extent along the principal axes" },
        { "b_m", "m", "intermediate extent" },
        { "c_m", "m", "smallest extent" },
        { "b_over_a", "", "axis ratio b/a" },
        { "c_over_a", "", "axis ratio c/a" },
        { "max_distance_m", "m", "largest distance of a particle from the centre of mass" },
        { "pair_contacts", "", "touching particle pairs" },
        { "wall_contacts", "", "touching particle-wall pairs" },
        { "coordination_number", "", "mean number of particle contacts per particle (2 pairs / N)" },
        { "max_overlap_over_rmin", "", "largest overlap divided by the smallest radius" },
        // Spin-up (spin.enabled; NaN otherwise).
        { "spin_period_target_h", "h", "period prescribed by the spin path" },
        { "spin_period_h", "h", "measured spin period of the main body about its largest-moment axis" },
        { "main_body_particles", "", "particles of the main body (not shed)" },
        { "disrupted", "", "1 once global disruption has been detected (the spin is no longer held)" },
        // Granular analysis (analysis.enabled; Eqs. 13-21).
        { "eta_b", "", "internal packing fraction: mean Voronoi packing of internal particles (Eq. 14)" },
        { "internal_particles", "", "particles deeper than analysis.internal_depth_m below the surface" },
        { "zero_contact_fraction", "", "fraction of main-body particles with no contact" },
        { "one_contact_fraction", "", "fraction of main-body particles with one contact" },
        { "s_max_Pa", "Pa", "largest RVE shear stress s = (s1 - s3)/2" },
        { "p_max_Pa", "Pa", "most compressive RVE mean stress p = (s1 + s2 + s3)/3 (Eq. 21b; compression negative)" },
        { "theta_max_deg", "deg", "largest mobilized friction angle asin(s/p) over the RVEs (Eq. 20)" },
        { "antisymmetry_max", "", "largest |antisymmetric| / |symmetric| part of an RVE stress" },
        { "rve_s_max", "", "index of the RVE with s_max" },
        { "rve_p_max", "", "index of the RVE with p_max" },
        { "rve_theta_max", "", "index of the RVE with theta_max" },
        { "rves", "", "number of RVEs" },
        { "voronoi_wall_s", "s", "wall time of the Voronoi tessellation of this row" },
        { "analysis_wall_s", "s", "wall time of the whole analysis pass of this row" },
    };
}

// Per-particle and per-RVE analysis fields in a snapshot (/analysis, kAnalysisFields and the RVE
// tables; docs/file-formats.md).
void writeGranularFields( Hdf5File& f, const GranularFields& g, const HostState& host )
{
    const std::uint64_t n = g.volume.size();
    f.createGroup( "/analysis" );
    f.writeDataset( "/analysis/voronoi_volume", g.volume, { n } );
    // Local packing fraction v_i / V_i (0 without a cell), for colouring in ParaView.
    std::vector<double> packing( n );
    for ( std::size_t i = 0; i < n; ++i )
        packing[i] = localPackingFraction( host.radius( i ), g.volume[i] );
    f.writeDataset( "/analysis/packing_fraction", packing, { n } );
    f.writeDataset( "/analysis/depth", g.depth, { n } );
    std::vector<double> stress;
    for ( const auto& t : g.stress.particle )
        stress.insert( stress.end(), t.begin(), t.end() );
    f.writeDataset( "/analysis/stress", stress, { n, 9 } );
    std::vector<std::int32_t> rve( g.stress.rve.begin(), g.stress.rve.end() );
    f.writeDataset( "/analysis/rve", rve, { n } );
    // The mobilized friction angle of each particle's RVE (Eq. 20; NaN outside every RVE).
    std::vector<double> rve_theta( n, std::numeric_limits<double>::quiet_NaN() );
    for ( std::size_t i = 0; i < n; ++i )
        if ( rve[i] >= 0 )
            rve_theta[i] = g.stress.rves[rve[i]].theta_deg;
    f.writeDataset( "/analysis/rve_theta_deg", rve_theta, { n } );
    const std::uint64_t m = g.stress.rves.size();
    std::vector<double> centre, sigma, principal, p, s, theta, volume, count;
    for ( const auto& r : g.stress.rves )
    {
        centre.insert( centre.end(), { r.centre.x, r.centre.y, r.centre.z } );
        sigma.insert( sigma.end(), r.sigma.begin(), r.sigma.end() );
        principal.insert( principal.end(), r.principal.begin(), r.principal.end() );
        p.push_back( r.p );
        s.push_back( r.s );
        theta.push_back( r.theta_deg );
        volume.push_back( r.volume );
        count.push_back( double( r.particles ) );
    }
    f.createGroup( "/analysis/rves" );
    f.writeDataset( "/analysis/rves/centre", centre, { m, 3 } );
    f.writeDataset( "/analysis/rves/stress", sigma, { m, 9 } );
    f.writeDataset( "/analysis/rves/principal", principal, { m, 3 } );
    f.writeDataset( "/analysis/rves/pressure", p, { m } );
    f.writeDataset( "/analysis/rves/shear", s, { m } );
    f.writeDataset( "/analysis/rves/theta_deg", theta, { m } );
    f.writeDataset( "/analysis/rves/volume", volume, { m } );
    f.writeDataset( "/analysis/rves/particles", count, { m } );
}

class Simulation
{
  public:
    Simulation( const Config& config, const RunOptions& options )
        : _config( config ), _options( options ), _dir( config.getString( "output.dir" ) ),
          _rng( static_cast<std::uint64_t>( config.getInt( "run.seed" ) ) ), _lock( _dir, "rubble run" ),
          _table( ( fs::path( _dir ) / "diagnostics.h5" ).string(), diagnosticColumns(), config.resolvedToml() )
    {
        // (_lock has created the folder.)
        removeStaleTemporaries();
        if ( !options.restart_path.empty() )
            restartFrom( options.restart_path );
        else if ( options.resume_latest && !latestCheckpoint( _dir ).empty() )
            resumeNewestReadable();
        else
            startFresh();
        _max_distance = config.getFloat( "safety.max_distance_m" );
        _branch_max_h = config.getFloat( "spin.branch_period_max_h" );
        _branch_min_h = config.getFloat( "spin.branch_period_min_h" );
        _branch_step_h = config.getFloat( "spin.branch_step_h" );
        if ( _max_distance == 0.0 )
            _max_distance = 1000.0 * std::max( _initial_extent, 1.0 );
    }

    RunSummary run()
    {
        const double t_end = _config.getFloat( "run.t_end_s" );
        const auto max_steps = static_cast<std::uint64_t>( _config.getInt( "run.max_steps" ) );
        const double snap_dt = _config.getFloat( "output.snapshot_interval_s" );
        const double ckpt_dt = _config.getFloat( "output.checkpoint_interval_s" );
        const double ckpt_wall = _config.getFloat( "output.checkpoint_wall_interval_s" );
        const double diag_dt = _config.getFloat( "output.diagnostics_interval_s" );
        const double after_disruption = _config.getFloat( "spin.stop_after_disruption_s" );
        Progress progress( _time, t_end, _config.getFloat( "output.progress_interval_wall_s" ) );
        auto next = [&]( double interval )
        { return interval > 0 ? ( std::floor( _time / interval + 1e-9 ) + 1 ) * interval : INFINITY; };
        double next_snap = next( snap_dt ), next_ckpt = next( ckpt_dt ), next_diag = next( diag_dt );
        double last_ckpt_wall = 0.0;
        const std::uint64_t first_step = _step;
        auto old_int = std::signal( SIGINT, onStopSignal );
        auto old_term = std::signal( SIGTERM, onStopSignal );
        g_stop_signal = 0;
        RunSummary summary;
        const double eps = 1e-9 * _dt;
        try
        {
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
            while ( _time < t_end - eps && ( max_steps == 0 || _step - first_step < max_steps ) && !disruptionStop() )
            {
                // The last step is shortened to end exactly at t_end (KDK with a variable step stays
                // second order); the nominal dt is what checkpoints store.
                step( std::min( _dt, t_end - _time ) );
                checkHealth();
                if ( _time >= next_diag - eps )
                {
                    writeDiagnostics();
                    next_diag = next( diag_dt );
                }
                if ( _time >= next_snap - eps )
                {
                    writeSnapshotFile();
                    next_snap = next( snap_dt );
                }
                const bool wall_due = ckpt_wall > 0 && progress.elapsedWall() - last_ckpt_wall >= ckpt_wall;
                if ( _time >= next_ckpt - eps || wall_due )
                {
                    writeCheckpoint();
                    next_ckpt = next( ckpt_dt );
                    last_ckpt_wall = progress.elapsedWall();
                }
                if ( !_options.quiet )
                    progress.update( _step, _time, _state.numOwned() );
                if ( g_stop_signal )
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
        }
        catch ( ... )
        {
            std::signal( SIGINT, old_int );
            std::signal( SIGTERM, old_term );
            throw;
        }
        std::signal( SIGINT, old_int );
        std::signal( SIGTERM, old_term );
        // Close with a complete set: diagnostics, snapshot and checkpoint of the final state. A run
        // stopped by a signal adds no diagnostics row off the grid, so that once resumed its time
        // series is the uninterrupted run's row for row (issue 15 item 14).
        if ( !summary.interrupted && ( _table.rows() == 0 || _table.row( _table.rows() - 1 )[1] != double( _step ) ) )
            writeDiagnostics( /*scheduled=*/false );
        if ( _last_snapshot_step != _step )
            writeSnapshotFile();
        if ( _last_checkpoint_step != _step )
            writeCheckpoint();
        if ( !_options.quiet )
            progress.update( _step, _time, _state.numOwned(), true );
        summary.steps = _step - first_step;
        summary.final_step = _step;
        summary.final_time_s = _time;
        summary.wall_s = progress.elapsedWall();
        summary.output_dir = _dir;
        summary.last_snapshot = stepName( _dir, "snap", _last_snapshot_step );
        summary.last_checkpoint = stepName( _dir, "checkpoint", _last_checkpoint_step );
        summary.diagnostics = ( fs::path( _dir ) / "diagnostics.h5" ).string();
        summary.collection = ( fs::path( _dir ) / "snapshots.xmf" ).string();
        return summary;
    }

  private:
    // A time step or stiffness off by orders of magnitude (run.dt_s = 1e-300, contact.k_n_N_m =
    // 1e300) would grind for ever: refuse, with the figure, a run that needs more steps to reach
    // t_end than run.step_budget (issue 15 item 17).
    void checkStepBudget( double remaining_s, const std::string& reason ) const
    {
        const double budget = double( _config.getInt( "run.step_budget" ) );
        const double steps = remaining_s > 0 ? remaining_s / _dt : 0.0;
        if ( budget > 0 && steps > budget )
        {
            char msg[400];
            std::snprintf( msg, sizeof msg,
                           "%s: %.3g s to run.t_end_s at a time step of %.6g s (%s) is %.3g steps, more than "
                           "run.step_budget = %.3g: check run.dt_s, contact.k_n_N_m and the radii, or raise "
                           "run.step_budget (0 = no bound)",
                           _config.sourceName().c_str(), remaining_s, _dt, reason.c_str(), steps, budget );
            throw InputError( msg );
        }
    }

    void startFresh()
    {
        HostState host = makeInitialState( _config, _rng );
        _state = copyState<Mem>( host );
        makeForces( host );
        const double dt_user = _config.getFloat( "run.dt_s" );
        std::string reason = "run.dt_s";
        _dt = dt_user > 0 ? dt_user : _forces->suggestedTimeStep( host, reason );
        std::fprintf( stderr, "rubble: time step %.6g s (%s)\n", _dt, reason.c_str() );
        // A run that cannot make progress is an error, not a run of 0 steps (issue 15 item 8).
        const double t_end = _config.getFloat( "run.t_end_s" );
        if ( !std::isfinite( _dt ) || !( _dt > 0 ) || _dt > t_end )
        {
            char msg[240];
            std::snprintf( msg, sizeof msg,
                           "%s: the time step %.6g s (%s) is not a positive number below run.t_end_s = %.6g s: "
                           "the run could not make progress",
                           _config.sourceName().c_str(), _dt, reason.c_str(), t_end );
            throw InputError( msg );
        }
        checkStepBudget( t_end - _time, reason );
        makeModules( host );
        if ( _spin )
            _spin->apply( _state, _time, 0.0 ); // on the path from the first step
        _forces->compute( _state, _time, 0.0, 0 );
        _initial_extent = computePrincipalAxes( host ).extent[0];
        // Never overwrite an earlier run silently: one with a checkpoint, or one killed before its
        // first (snapshots, diagnostics). --resume of the latter starts it again.
        const std::string checkpoint = latestCheckpoint( _dir );
        const auto snaps = stepFiles( _dir, "snap" );
        const std::string earlier = !checkpoint.empty() ? checkpoint : snaps.empty() ? "" : snaps.back().second;
        if ( !earlier.empty() && !_options.overwrite && !_options.resume_latest )
            throw InputError( "output directory '" + _dir + "' holds an earlier run ('" + earlier +
                              "'): resume it with --resume, choose another output.dir (or --output-dir), or pass "
                              "--overwrite to replace it" );
        if ( !earlier.empty() && _options.resume_latest && checkpoint.empty() )
            std::fprintf( stderr,
                          "rubble: note: no checkpoint in '%s' (the run stopped before its first): starting "
                          "it again\n",
                          _dir.c_str() );
        for ( const char* prefix : { "snap", "checkpoint", "failed" } )
            for ( const auto& [s, f] : stepFiles( _dir, prefix ) )
            {
                fs::remove( f );
                fs::remove( fs::path( f ).replace_extension( ".xmf" ) );
            }
    }

    // Temporary files of a killed writer ("NAME.tmp.PID"): the folder's lock says no other process
    // writes here, so every one is stale (issue 15, leftovers).
    void removeStaleTemporaries()
    {
        std::error_code ec;
        for ( const auto& e : fs::directory_iterator( _dir, ec ) )
        {
            const std::string name = e.path().filename().string();
            const auto at = name.rfind( ".tmp." );
            if ( at != std::string::npos && at + 5 < name.size() &&
                 name.find_first_not_of( "0123456789", at + 5 ) == std::string::npos )
            {
                std::fprintf( stderr, "rubble: note: removing '%s' (left by a killed run)\n", e.path().c_str() );
                fs::remove( e.path(), ec );
            }
        }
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
        if ( _config.getBool( "spin.enabled" ) )
            _spin = std::make_unique<SpinController>( _config, host );
        if ( _config.getBool( "analysis.enabled" ) && _forces->hasContacts() )
            _granular = std::make_unique<GranularDiagnostics>( _config, pileShapeOf( _config ), host );
    }

    static double minRadius( const HostState& h )
    {
        double r = INFINITY;
        for ( Index i = 0; i < h.numOwned(); ++i )
            r = std::min( r, h.radius( i ) );
        return r;
    }

    // --resume: the newest checkpoint, or, when it cannot be read (a disk that filled up, a file
    // damaged later), the newest older one that can, with a message (issue 15 item 13). The file is
    // read completely before any state changes, so a failed attempt leaves nothing behind.
    void resumeNewestReadable()
    {
        const auto files = stepFiles( _dir, "checkpoint" );
        std::string failures;
        for ( auto it = files.rbegin(); it != files.rend(); ++it )
        {
            try
            {
                restartFrom( it->second );
                if ( !failures.empty() )
                    std::fprintf(
                        stderr,
                        "rubble: note: resumed from the older checkpoint '%s'; newer ones could not be read:%s\n",
                        it->second.c_str(), failures.c_str() );
                return;
            }
            catch ( const IoError& e )
            {
                failures += "\n  " + it->second + ": " + e.what();
            }
        }
        throw IoError( "no checkpoint in '" + _dir + "' can be read:" + failures +
                       "\n(remove them, or run with --overwrite to start again)" );
    }

    void restartFrom( const std::string& path )
    {
        SnapshotData data = readSnapshot( path, /*require_checkpoint=*/true );
        try
        {
            validateParticles( data.particles, path );
        }
        catch ( const InputError& e ) // a checkpoint's particles are not user input: a damaged file
        {
            throw IoError( std::string( "damaged checkpoint: " ) + e.what() );
        }
        const auto changed = changedKeys( data.meta.config_toml, _config.resolvedToml() );
        if ( !changed.empty() )
        {
            std::string list;
            for ( const auto& k : changed )
                list += " " + k;
            std::fprintf( stderr, "rubble: note: restarting from '%s' with changed keys:%s\n", path.c_str(),
                          list.c_str() );
        }
        _state = copyState<Mem>( data.particles );
        makeForces( data.particles );
        _time = data.meta.time_s;
        _step = data.meta.step;
        // The checkpoint's time step, unless run.dt_s is given: a hold branched with another dt (the
        // time-step convergence check of docs/spinup.md) or a resumed run of such a hold.
        _dt = data.meta.dt_s;
        const double dt_user = _config.getFloat( "run.dt_s" );
        if ( dt_user > 0 && dt_user != _dt )
        {
            std::fprintf( stderr, "rubble: note: time step %.9g s from run.dt_s (the checkpoint's is %.9g s)\n",
                          dt_user, _dt );
            _dt = dt_user;
        }
        checkStepBudget( _config.getFloat( "run.t_end_s" ) - _time, dt_user > 0 ? "run.dt_s" : "the checkpoint's" );
        _rng.setState( data.checkpoint.rng_state );
        _resumed = true;
        _last_checkpoint_step = _step;
        // Forces and torques of the last step come from the file (not recomputed), and the contact
        // history and kept gravity from /checkpoint: bitwise resume.
        _forces->restoreFrom( data.checkpoint, _state );
        makeModules( data.particles );
        if ( _spin )
            _spin->restoreFrom( data.checkpoint, data.particles );
        _checkpoint_extra.modules = data.checkpoint.modules;
        _initial_extent = computePrincipalAxes( data.particles ).extent[0];
        _table.resumeFrom( _time );
        dropBranchesAfter( _time );
        const double every = _config.getFloat( "analysis.interval_s" );
        _last_analysis_slot = every > 0 ? std::floor( _time / every + 1e-9 ) : -1.0;
        for ( const auto& [s, f] : stepFiles( _dir, "snap" ) )
        {
            if ( s > _step )
                fs::remove( f );
            else
                _snapshots.push_back( xdmfEntryFor( f ) );
            if ( s == _step )
                _last_snapshot_step = _step; // a finished run resumed: its final snapshot is there
        }
        std::fprintf( stderr, "rubble: resuming from '%s' at step %llu, t = %.9g s\n", path.c_str(),
                      static_cast<unsigned long long>( _step ), _time );
    }

    void step( double h )
    {
        leapfrogStep( Exec(), _state, h,
                      [&]
                      {
                          _time += h;
                          _forces->compute( _state, _time, h, _step + 1 );
                      } );
        ++_step;
        if ( _spin )
        {
            _spin->apply( _state, _time, h );
            writeBranchCheckpoints( _time - h );
        }
    }

    void checkHealth()
    {
        const Moments mom = computeMoments( Exec(), _state );
        const StateHealth h = rubble::checkHealth( Exec(), _state, mom.centreOfMass() );
        const ContactStats* cs = _forces->contactStats();
        const double overlap = cs ? cs->max_overlap / _r_min : 0.0;
        const double warn = _config.getFloat( "contact.overlap_warn_fraction" );
        const double stop = _config.getFloat( "contact.overlap_stop_fraction" );
        if ( overlap > warn && overlap > 1.25 * _last_overlap_warning && overlap <= stop )
        {
            std::fprintf( stderr,
                          "rubble: WARNING: step %llu, t = %.6g s: largest overlap %.3g%% of the smallest radius "
                          "(above contact.overlap_warn_fraction = %.3g%%): k_N is too soft for this load or dt too "
                          "large\n",
                          static_cast<unsigned long long>( _step ), _time, 100 * overlap, 100 * warn );
            _last_overlap_warning = overlap;
        }
        if ( h.non_finite == 0 && h.max_distance <= _max_distance && overlap <= stop )
            return;
        const std::string failed = stepName( _dir, "failed", _step );
        const HostState host = copyState<Kokkos::HostSpace>( _state );
        saveModules( host );
        writeSnapshot( failed, host, metadata(), &_checkpoint_extra );
        std::ostringstream os;
        os << "step " << _step << ", t = " << _time << " s: ";
        if ( h.non_finite )
            os << h.non_finite << " particle(s) have a non-finite position, velocity or force";
        else if ( overlap > stop )
            os << "the largest overlap is " << 100 * overlap << "% of the smallest radius, above "
               << "contact.overlap_stop_fraction = " << 100 * stop << "% (k_N = " << _forces->kN() << " N/m)";
        else
            os << "a particle is " << h.max_distance
               << " m from the centre of mass, beyond safety.max_distance_m = " << _max_distance << " m";
        os << ". The state is in '" << failed << "'";
        if ( _last_checkpoint_step != ~std::uint64_t( 0 ) )
            os << "; the last good checkpoint is '" << stepName( _dir, "checkpoint", _last_checkpoint_step ) << "'";
        os << ". Try a smaller run.dt_s" << ( overlap > stop ? " or a stiffer contact.k_n_N_m." : "." );
        throw RunError( os.str() );
    }

    RunMetadata metadata() const { return { _time, _step, _dt, _config.resolvedToml() }; }

    // scheduled: a row of the diagnostics interval (the disruption test looks at these only, so a
    // run split by a restart decides as an uninterrupted one does).
    void writeDiagnostics( bool scheduled = true )
    {
        const Moments mom = computeMoments( Exec(), _state );
        const double pe = _forces->potentialEnergy( _state );
        const StateHealth h = rubble::checkHealth( Exec(), _state, mom.centreOfMass() );
        const HostState host = copyState<Kokkos::HostSpace>( _state );
        const PrincipalAxes ax = computePrincipalAxes( host );
        // Analysis passes at multiples of analysis.interval_s (a function of time: a restart keeps the schedule).
        const double every = _config.getFloat( "analysis.interval_s" );
        const double slot = every > 0 ? std::floor( _time / every + 1e-9 ) : double( _table.rows() );
        const bool analyse =
            _granular && ( every <= 0 || !scheduled || _table.rows() == 0 || slot > _last_analysis_slot );
        GranularRow g;
        if ( analyse )
            granularPass( host, g );
        if ( analyse )
            _last_analysis_slot = slot;
        if ( _spin && scheduled )
            _spin->observe( _time, ax.ratioBA(), ax.ratioCA(), g.eta_b, analyse );
        const Vec3 p = mom.momentum(), l = mom.angularMomentum();
        const ContactStats* cs = _forces->contactStats();
        _table.append( { _time,
                         double( _step ),
                         mom.mass,
                         mom.ke_trans,
                         mom.ke_rot,
                         pe,
                         mom.kineticEnergy() + pe,
                         p.x,
                         p.y,
                         p.z,
                         l.x,
                         l.y,
                         l.z,
                         ax.extent[0],
                         ax.extent[1],
                         ax.extent[2],
                         ax.ratioBA(),
                         ax.ratioCA(),
                         h.max_distance,
                         double( cs ? cs->pair_contacts : 0 ),
                         double( cs ? cs->wall_contacts : 0 ),
                         cs ? 2.0 * double( cs->pair_contacts ) / double( _state.numOwned() ) : 0.0,
                         cs ? cs->max_overlap / _r_min : 0.0,
                         _spin ? _spin->targetPeriodHours( _time ) : NAN,
                         _spin ? _spin->measuredPeriodHours() : NAN,
                         _spin ? double( _spin->mainBodyParticles() ) : NAN,
                         _spin ? double( _spin->disrupted() ) : NAN,
                         g.eta_b,
                         g.internal,
                         g.zero_contact_fraction,
                         g.one_contact_fraction,
                         g.s_max,
                         g.p_max,
                         g.theta_max_deg,
                         g.antisymmetry_max,
                         g.rve_s_max,
                         g.rve_p_max,
                         g.rve_theta_max,
                         g.rves,
                         g.voronoi_s,
                         g.pass_s } );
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
        const std::string path = stepName( _dir, "snap", _step );
        const HostState host = copyState<Kokkos::HostSpace>( _state );
        GranularRow row;
        const GranularFields* fields = _granular ? &granularPass( host, row ) : nullptr;
        _snapshots.push_back( writeSnapshot( path, host, metadata(), nullptr,
                                             [&]( Hdf5File& f )
                                             {
                                                 if ( fields )
                                                     writeGranularFields( f, *fields, host );
                                             } ) );
        writeTextFileAtomic( ( fs::path( _dir ) / "snapshots.xmf" ).string(), xdmfCollection( _snapshots ) );
        _last_snapshot_step = _step;
    }

    // A checkpoint each time the prescribed period crosses a grid mark of the branch window, so that
    // hold runs of a T_c3 search branch from the spin-up instead of redoing it.
    void writeBranchCheckpoints( double t_before )
    {
        const double hi = _branch_max_h, lo = _branch_min_h, grid = _branch_step_h;
        if ( hi <= 0 )
            return;
        const double before = _spin->targetPeriodHours( t_before ), now = _spin->targetPeriodHours( _time );
        // Marks m with now <= m < before (the period falls during spin-up).
        const double m = std::ceil( now / grid - 1e-9 ) * grid;
        if ( !( m < before - 1e-12 && m >= lo - 1e-12 && m <= hi + 1e-12 ) )
            return;
        char name[64];
        std::snprintf( name, sizeof name, "branch_T%.4fh.h5", m );
        const std::string path = ( fs::path( _dir ) / name ).string();
        const HostState host = copyState<Kokkos::HostSpace>( _state );
        saveModules( host );
        writeSnapshot( path, host, metadata(), &_checkpoint_extra );
        const std::string index = ( fs::path( _dir ) / "branches.csv" ).string();
        std::string text;
        if ( fs::exists( index ) )
        {
            std::ifstream in( index );
            text.assign( std::istreambuf_iterator<char>( in ), std::istreambuf_iterator<char>() );
        }
        else
            text = "# period_mark_h, time_s, step, period_at_checkpoint_h, file\n";
        char row[256];
        std::snprintf( row, sizeof row, "%.4f, %.17g, %llu, %.10f, %s\n", m, _time,
                       static_cast<unsigned long long>( _step ), now, name );
        writeTextFileAtomic( index, text + row );
        if ( !_options.quiet )
            std::fprintf( stderr,
                          "rubble: branch checkpoint %s (T = %.6f h at t = %.9g s; hold runs: --restart it "
                          "with --set spin.hold_from_s=%.17g)\n",
                          path.c_str(), now, _time, _time );
    }

    // A resumed spin-up passes the marks after its checkpoint again: their rows (and files) are rewritten.
    void dropBranchesAfter( double t )
    {
        const std::string index = ( fs::path( _dir ) / "branches.csv" ).string();
        if ( !fs::exists( index ) )
            return;
        std::ifstream in( index );
        std::string line, kept;
        while ( std::getline( in, line ) )
        {
            double mark = 0, time = 0;
            if ( line.empty() || line[0] == '#' || std::sscanf( line.c_str(), "%lf, %lf", &mark, &time ) != 2 ||
                 time <= t + 1e-9 * std::max( 1.0, std::abs( t ) ) )
                kept += line + "\n";
        }
        in.close();
        writeTextFileAtomic( index, kept );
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
        const HostState host = copyState<Kokkos::HostSpace>( _state );
        saveModules( host );
        const std::string path = stepName( _dir, "checkpoint", _step );
        writeSnapshot( path, host, metadata(), &_checkpoint_extra );
        _last_checkpoint_step = _step;
        // Keep the two newest checkpoints.
        auto files = stepFiles( _dir, "checkpoint" );
        for ( std::size_t k = 0; k + 2 < files.size(); ++k )
        {
            fs::remove( files[k].second );
            fs::remove( fs::path( files[k].second ).replace_extension( ".xmf" ) );
        }
    }

    std::unique_ptr<SpinController> _spin;
    std::unique_ptr<GranularDiagnostics> _granular;
    const Config& _config;
    RunOptions _options;
    std::string _dir;
    Random _rng;
    FolderLock _lock; // one run per output folder, from before the first file is touched
    TimeSeriesTable _table;
    DeviceState _state;
    std::unique_ptr<ForceField> _forces;
    double _r_min = 1.0;
    double _last_overlap_warning = 0.0;
    bool _resolution_warned = false;
    double _last_analysis_slot = -1.0;
    double _branch_max_h = 0.0, _branch_min_h = 0.0, _branch_step_h = 0.01;
    GranularRow _granular_row;
    GranularFields _granular_fields;
    std::uint64_t _granular_step = ~std::uint64_t( 0 );
    CheckpointState _checkpoint_extra; // contact history and module state join here with their issues
    std::vector<XdmfEntry> _snapshots;
    double _time = 0.0, _dt = 0.0, _initial_extent = 0.0, _max_distance = 0.0;
    std::uint64_t _step = 0;
    std::uint64_t _last_snapshot_step = ~std::uint64_t( 0 ), _last_checkpoint_step = ~std::uint64_t( 0 );
    bool _resumed = false;
};
} // namespace

std::vector<std::string> resolvedKeyLines( const std::string& t )
{
    std::vector<std::string> out;
    std::istringstream in( t );
    std::string section, line;
    while ( std::getline( in, line ) )
    {
        if ( line.empty() || line[0] == '#' )
            continue;
        if ( line[0] == '[' )
            section = line.substr( 1, line.size() - 2 );
        else
            out.push_back( section + "." + line );
    }
    return out;
}

std::string latestCheckpoint( const std::string& dir )
{
    const auto files = stepFiles( dir, "checkpoint" );
    return files.empty() ? std::string() : files.back().second;
}

RunSummary runSimulation( const Config& config, const RunOptions& options )
{
    Simulation sim( config, options );
    return sim.run();
}
} // namespace rubble
