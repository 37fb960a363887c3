// `rubble run [CONFIG]`: a simulation from a configuration (the embedded demo without one); builds
// the pile first where initial.kind = "build" and the pile is not current; prints the outputs and,
// for a spin-up, T_c1 and T_c2.
#include "Subcommand.hpp"

#include "core/Comm.hpp"
#include "core/Config.hpp"
#include "core/CpuBudget.hpp"
#include "core/app/pile/PileBuilder.hpp"
#include "core/app/run/RunDriver.hpp"
#include "core/app/run/RunParams.hpp"
#include "core/app/run/SpinLimits.hpp"
#include "core/app/run/SpinParams.hpp"

#include <rubble/DemoConfig.hpp>
#include <rubble/Version.hpp>

#include <Kokkos_Core.hpp>

#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

namespace rubble
{
namespace
{
struct RunCommandOptions
{
    std::string config; // empty: the embedded default
    std::vector<std::string> overrides;
    std::string output_dir;
    RunOptions run;
};

int runCommand( const RunCommandOptions& o )
{
    Config c = o.config.empty() ? Config::fromString( kDemoConfigToml, "embedded default (configs/demo.toml)" )
                                : Config::fromFile( o.config );
    for ( const auto& s : o.overrides )
        c.set( s );
    if ( !o.output_dir.empty() )
        c.set( "output.dir=" + o.output_dir );
    std::cerr << "rubble " << kVersion << " (" << kGitDescribe
              << "): " << ( o.config.empty() ? "embedded default configuration" : o.config ) << ", Kokkos "
              << Kokkos::DefaultExecutionSpace::name() << " with " << Kokkos::DefaultExecutionSpace::concurrency()
              << " thread(s)"
              << ( Comm::world().parallel() ? " on each of " + std::to_string( Comm::world().size() ) + " MPI ranks"
                                            : std::string() )
              << "\n";
    if ( std::is_same_v<Kokkos::DefaultExecutionSpace, Kokkos::DefaultHostExecutionSpace> )
    {
        const std::string busy = oversubscriptionWarning( Kokkos::DefaultExecutionSpace::concurrency(), usableCores(),
                                                          otherRunnableProcesses() );
        if ( !busy.empty() )
        {
            const char* policy = std::getenv( "OMP_WAIT_POLICY" );
            std::cerr << "rubble: WARNING: " << busy << " (OMP_WAIT_POLICY = " << ( policy ? policy : "unset" )
                      << "; rubble sets it passive when the cores are shared at its start)\n";
        }
    }
    // A pile to build unless the run resumes (--resume with no checkpoint yet starts fresh).
    const bool fresh = o.run.restart_path.empty() &&
                       ( !o.run.resume_latest || latestCheckpoint( OutputParams::fromConfig( c ).dir ).empty() );
    const Comm& world = Comm::world();
    if ( InitialParams::fromConfig( c ).kind == "build" && fresh && world.writes() )
    {
        if ( pileIsCurrent( c ) )
            std::cerr << "rubble: using the pile " << BuildParams::fromConfig( c ).output
                      << " (built earlier from the same [build] keys)\n";
        else
        {
            const auto b = buildPile( c, o.run.quiet );
            std::cerr << "rubble: built the pile " << b.output << " in " << b.wall_s << " s:\n"
                      << PileSummary::markdownHeader() << b.summary.markdownRow();
        }
    }
    world.barrier(); // the pile rank 0 built is there for every rank
    const auto s = runSimulation( c, o.run );
    if ( !world.writes() )
        return s.interrupted ? 130 : 0;
    std::cout << ( s.interrupted ? "interrupted" : "finished" ) << ": " << s.steps << " steps in " << s.wall_s
              << " s wall; t = " << s.final_time_s << " s (step " << s.final_step << ")\n"
              << "outputs in " << s.output_dir << "/:\n"
              << "  diagnostics   " << s.diagnostics << "   (scripts/plot-diagnostics.py)\n"
              << "  snapshots     " << s.collection << "   (open in ParaView: all snapshots as a time series)\n"
              << "  last snapshot " << s.last_snapshot << "\n"
              << "  checkpoint    " << s.last_checkpoint << "   (rubble run CONFIG --resume)\n";
    if ( SpinParams::fromConfig( c ).enabled )
        std::cout << spinLimitsReport( s.diagnostics, c );
    return s.interrupted ? 130 : 0;
}
} // namespace

Subcommand addRunCommand( CLI::App& app )
{
    auto o = std::make_shared<RunCommandOptions>();
    auto* run = app.add_subcommand( "run", "Run a simulation from a TOML configuration (default: the embedded demo)" );
    run->add_option( "config", o->config, "Configuration file (TOML); omit for the embedded default" )
        ->check( notEmptyName() );
    run->add_option( "--set", o->overrides, "Override a key: section.key=value (repeatable)" );
    run->add_option( "--output-dir,-o", o->output_dir, "Same as --set output.dir=DIR" )->check( notEmptyName() );
    auto* restart = run->add_option( "--restart", o->run.restart_path, "Resume from this checkpoint file" )
                        ->check( CLI::ExistingFile );
    run->add_flag( "--resume", o->run.resume_latest, "Resume from the newest checkpoint in output.dir, if any" )
        ->excludes( restart );
    run->add_flag( "--overwrite", o->run.overwrite, "Replace an earlier run's files in output.dir" );
    run->add_flag( "--quiet,-q", o->run.quiet, "No progress lines" );
    return { run, true, [o] { return runCommand( *o ); }, true };
}
} // namespace rubble
