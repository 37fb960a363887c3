// rubble: soft-sphere DEM for self-gravitating rubble piles. The entry point is thin: parse the
// command line, validate, call the library; every error is printed as "rubble: error: ...".
#include "Info.hpp"
#include "ShapeCommand.hpp"
#include "StudyCommand.hpp"

#include "analysis/ContinuumTheory.hpp"
#include "core/Config.hpp"
#include "core/Error.hpp"
#include "core/Hdf5File.hpp"
#include "core/build/PileBuilder.hpp"
#include "core/run/RunDriver.hpp"
#include "core/run/SpinLimits.hpp"

#include <rubble/DemoConfig.hpp>
#include <rubble/Version.hpp>

#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <new>
#include <thread>
#include <vector>

namespace
{
constexpr const char* kDescription =
    "rubble - soft-sphere discrete element solver for self-gravitating granular bodies (rubble-pile asteroids).\n"
    "Units are SI (m, kg, s); periods are in hours. Kokkos options (e.g. --kokkos-threads=2) may be given too.\n";

constexpr const char* kExamples =
    "\nExamples:\n"
    "  rubble run                          run the embedded default (configs/demo.toml: a small Didymos\n"
    "                                      rubble pile built, then spun up to disruption, ~2 min)\n"
    "  rubble run my.toml --set run.t_end_s=5000\n"
    "  rubble run my.toml --resume         continue from the newest checkpoint in output.dir\n"
    "  rubble build configs/build-rcp-small.toml   a small Didymos RCP rubble pile (pile file + Table-2 row)\n"
    "  rubble shape ../shared/data/shapes/Didymos_A_vert_met.csv --period-h 2.26\n"
    "  rubble study configs/studies/table3-small.toml -j 2   Table 3 (T_c1, T_c2, T_c3, phi) at a size that runs here\n"
    "  rubble info output/snap_0000000100.h5\n"
    "  rubble config --defaults > my.toml  every key with its default, unit and range\n";

} // namespace

int main( int argc, char* argv[] )
{
    // --kokkos-* arguments go to Kokkos, which is initialised only by the subcommands that compute.
    std::vector<char*> kokkos_args{ argv[0] }, cli_args;
    for ( int i = 0; i < argc; ++i )
        ( i > 0 && std::string( argv[i] ).rfind( "--kokkos-", 0 ) == 0 ? kokkos_args : cli_args ).push_back( argv[i] );
    // --kokkos-threads / --kokkos-num-threads: a whole number from 1 to the hardware threads
    // (issue 15 item 5: 0 crashed in the first scan, 999 inside Kokkos, -3 and abc aborted).
    for ( std::size_t i = 1; i < kokkos_args.size(); ++i )
    {
        const std::string a = kokkos_args[i];
        for ( const char* key : { "--kokkos-threads=", "--kokkos-num-threads=" } )
            if ( a.rfind( key, 0 ) == 0 )
            {
                const std::string v = a.substr( std::string( key ).size() );
                const unsigned hw = std::max( 1u, std::thread::hardware_concurrency() );
                char* end = nullptr;
                const long n = v.empty() ? 0 : std::strtol( v.c_str(), &end, 10 );
                if ( v.empty() || *end != '\0' || n < 1 || n > long( hw ) )
                {
                    std::cerr << "rubble: error: " << a << ": accepted: a whole number of threads from 1 to " << hw
                              << " (this machine's hardware threads)\n";
                    return 2;
                }
            }
    }
    int kokkos_argc = static_cast<int>( kokkos_args.size() );
    std::unique_ptr<Kokkos::ScopeGuard> kokkos;
    auto initKokkos = [&] { kokkos = std::make_unique<Kokkos::ScopeGuard>( kokkos_argc, kokkos_args.data() ); };

    CLI::App app( kDescription, "rubble" );
    app.footer( kExamples );
    app.require_subcommand( 1 );

    // run
    auto* run = app.add_subcommand( "run", "Run a simulation from a TOML configuration (default: the embedded demo)" );
    std::string run_config;
    std::vector<std::string> overrides;
    rubble::RunOptions options;
    std::string output_dir;
    // An empty name is a mistake (an unset shell variable), not "the default" (issue 15, leftovers).
    const auto not_empty = []( const std::string& v )
    { return v.empty() ? std::string( "an empty name: give a path (omit the option for its default)" ) : ""; };
    run->add_option( "config", run_config, "Configuration file (TOML); omit for the embedded default" )
        ->check( not_empty );
    run->add_option( "--set", overrides, "Override a key: section.key=value (repeatable)" );
    run->add_option( "--output-dir,-o", output_dir, "Same as --set output.dir=DIR" )->check( not_empty );
    auto* restart_opt = run->add_option( "--restart", options.restart_path, "Resume from this checkpoint file" )
                            ->check( CLI::ExistingFile );
    run->add_flag( "--resume", options.resume_latest, "Resume from the newest checkpoint in output.dir, if any" )
        ->excludes( restart_opt );
    run->add_flag( "--overwrite", options.overwrite, "Replace an earlier run's files in output.dir" );
    run->add_flag( "--quiet,-q", options.quiet, "No progress lines" );

    auto* build =
        app.add_subcommand( "build", "Build a rubble-pile model from a shape model (Table 2 configurations)" );
    std::string build_config;
    std::vector<std::string> build_overrides;
    bool build_quiet = false;
    build->add_option( "config", build_config, "Builder configuration (TOML, [build] keys; see configs/build-*.toml)" )
        ->required();
    build->add_option( "--set", build_overrides, "Override a key: section.key=value (repeatable)" );
    build->add_flag( "--quiet,-q", build_quiet, "No progress lines" );
    auto* study = app.add_subcommand(
        "study",
        "A study: piles, spin-ups and T_c3 hold runs side by side, then the tables (T_c1-3, phi, kappa fits)" );
    rubble::StudyCommandOptions study_opt;
    study->add_option( "study", study_opt.file, "Study file (TOML; see configs/studies/)" )
        ->required()
        ->check( CLI::ExistingFile );
    study->add_option( "--parallel-jobs,-j", study_opt.parallel_jobs, "Jobs side by side (default: the study file's)" )
        ->check( CLI::PositiveNumber );
    study
        ->add_option( "--threads-per-job", study_opt.threads_per_job,
                      "Threads of each job (default: the study file's)" )
        ->check( CLI::PositiveNumber );
    study->add_option( "--case", study_opt.cases, "Only this case (repeatable)" );
    study->add_option( "--set", study_opt.sets,
                       "Override a key of every case, after the study file's own: section.key=value (repeatable; "
                       "e.g. another asteroid's build.shape_file and build.bulk_density_kg_m3), or of the study "
                       "itself: study.search_max_h=4.0" );
    study->add_option( "--dir", study_opt.dir,
                       "Folder of the study's jobs and tables (default: the study file's dir)" );
    study
        ->add_option( "--status-interval", study_opt.status_interval_s,
                      "Wall seconds between progress reports (simulated time, ETA) of the running jobs; 0: none" )
        ->check( CLI::NonNegativeNumber )
        ->capture_default_str();
    study->add_flag( "--piles-only", study_opt.piles_only, "Build the piles only (a batch script's first stage)" );
    study->add_flag( "--dry-run", study_opt.dry_run, "Print the jobs that would start now; run nothing" );
    study->add_flag( "--tabulate", study_opt.tabulate, "Write the tables from the jobs finished so far; run nothing" );
    study->add_flag( "--emit-batch", study_opt.emit_batch,
                     "Write Slurm scripts (piles, one array task per case, tables) instead of running" );
    auto* shape = app.add_subcommand( "shape", "Shape-model volume, D_eq, extents, moments and surface slopes" );
    rubble::ShapeCommandOptions shape_opt;
    shape
        ->add_option( "file", shape_opt.file, "Shape model (.obj, or vertex .csv); omit for the embedded Didymos-like" )
        ->check( CLI::ExistingFile );
    shape->add_option( "--facets", shape_opt.facets, "Facet CSV of a vertex/facet pair (default: found beside it)" );
    shape->add_option( "--units", shape_opt.units, "Length unit of the file: m, km, auto" )
        ->check( CLI::IsMember( { "m", "km", "auto" } ) )
        ->capture_default_str();
    // Finite values in physical ranges (issue 15 item 10: nan and 1e-300 gave NaN tables with exit 0).
    auto finiteIn = []( double lo, double hi, bool zero_ok )
    {
        return CLI::Validator(
            [=]( std::string& text ) -> std::string
            {
                char* end = nullptr;
                const double v = std::strtod( text.c_str(), &end );
                if ( text.empty() || *end != '\0' || !std::isfinite( v ) ||
                     !( ( zero_ok && v == 0.0 ) || ( v >= lo && v <= hi ) ) )
                {
                    char msg[128];
                    std::snprintf( msg, sizeof msg, "accepted: %sa number in [%g, %g]", zero_ok ? "0 or " : "", lo,
                                   hi );
                    return msg;
                }
                return "";
            },
            "FINITE" );
    };
    shape->add_option( "--period-h", shape_opt.period_h, "Spin period for the slopes, h (0 = no spin)" )
        ->check( finiteIn( 1e-3, 1e6, true ) )
        ->capture_default_str();
    shape->add_option( "--density", shape_opt.density, "Bulk density for the slopes, kg/m^3" )
        ->check( finiteIn( 1.0, 1e5, false ) )
        ->capture_default_str();
    shape->add_option( "--sample-facets", shape_opt.sample_facets,
                       "Evaluate the slopes at about this many facets, evenly spread (0 = all; the exact field is "
                       "O(F) per facet: a 1M-facet model at 5000 facets takes minutes instead of days)" );
    shape->add_option( "--output,-o", shape_opt.output, "Write the per-facet slope map (HDF5)" );
    shape->add_option( "--export-obj", shape_opt.export_obj, "Write the centred, aligned mesh as OBJ (m)" );

    auto* theory = app.add_subcommand(
        "theory", "Continuum spin limits kappa(phi) of a cohesionless sphere: Drucker-Prager upper and lower limits" );
    double phi_min = 5, phi_max = 60, phi_step = 5, theory_nu = 0.25;
    std::string theory_csv;
    theory->add_option( "--phi-min", phi_min, "Smallest friction angle, deg" )->capture_default_str();
    theory->add_option( "--phi-max", phi_max, "Largest friction angle, deg" )->capture_default_str();
    theory->add_option( "--phi-step", phi_step, "Step, deg" )->check( CLI::PositiveNumber )->capture_default_str();
    theory->add_option( "--nu", theory_nu, "Poisson's ratio of the elastic lower limit" )
        ->check( CLI::Range( 0.0, 0.4999 ) )
        ->capture_default_str();
    theory->add_option( "--csv", theory_csv, "Also write the table as CSV (scripts/plot-theory.py plots it)" );

    auto* info =
        app.add_subcommand( "info", "Print what a rubble HDF5 file (snapshot, checkpoint, diagnostics) holds" );
    std::string info_file;
    bool info_config = false;
    info->add_option( "file", info_file, "HDF5 file" )->required();
    info->add_flag( "--config", info_config, "Also print the configuration stored in the file" );

    auto* config = app.add_subcommand( "config", "Configuration keys: list, defaults, check a file" );
    bool list_keys = false, defaults = false, markdown = false;
    std::string check_file;
    config->add_flag( "--list", list_keys, "One line per key: name, default, accepted values" );
    config->add_flag( "--defaults", defaults, "A TOML file with every key, its default and documentation" );
    config->add_flag( "--markdown", markdown, "The key reference as Markdown (docs/config.md)" );
    config->add_option( "--check", check_file, "Validate a configuration file and print it resolved" );

    auto* version = app.add_subcommand( "version", "Version, build and Kokkos configuration" );

    try
    {
        app.parse( static_cast<int>( cli_args.size() ), cli_args.data() );
    }
    catch ( const CLI::ParseError& e )
    {
        // --help and --version print and exit 0; every misuse of the command line is bad input (2).
        return app.exit( e ) == 0 ? 0 : 2;
    }

    try
    {
        if ( *run )
        {
            initKokkos();
            rubble::Config c = run_config.empty() ? rubble::Config::fromString( rubble::kDemoConfigToml,
                                                                                "embedded default (configs/demo.toml)" )
                                                  : rubble::Config::fromFile( run_config );
            for ( const auto& o : overrides )
                c.set( o );
            if ( !output_dir.empty() )
                c.set( "output.dir=" + output_dir );
            std::cerr << "rubble " << rubble::kVersion << " (" << rubble::kGitDescribe
                      << "): " << ( run_config.empty() ? "embedded default configuration" : run_config ) << ", Kokkos "
                      << Kokkos::DefaultExecutionSpace::name() << " with "
                      << Kokkos::DefaultExecutionSpace::concurrency() << " thread(s)\n";
            // A pile to build unless the run resumes (--resume with no checkpoint yet starts fresh).
            const bool fresh =
                options.restart_path.empty() &&
                ( !options.resume_latest || rubble::latestCheckpoint( c.getString( "output.dir" ) ).empty() );
            if ( c.getString( "initial.kind" ) == "build" && fresh )
            {
                if ( rubble::pileIsCurrent( c ) )
                    std::cerr << "rubble: using the pile " << c.getString( "build.output" )
                              << " (built earlier from the same [build] keys)\n";
                else
                {
                    const auto b = rubble::buildPile( c, options.quiet );
                    std::cerr << "rubble: built the pile " << b.output << " in " << b.wall_s << " s:\n"
                              << rubble::PileSummary::markdownHeader() << b.summary.markdownRow();
                }
            }
            const auto s = rubble::runSimulation( c, options );
            std::cout << ( s.interrupted ? "interrupted" : "finished" ) << ": " << s.steps << " steps in " << s.wall_s
                      << " s wall; t = " << s.final_time_s << " s (step " << s.final_step << ")\n"
                      << "outputs in " << s.output_dir << "/:\n"
                      << "  diagnostics   " << s.diagnostics << "   (scripts/plot-diagnostics.py)\n"
                      << "  snapshots     " << s.collection << "   (open in ParaView: all snapshots as a time series)\n"
                      << "  last snapshot " << s.last_snapshot << "\n"
                      << "  checkpoint    " << s.last_checkpoint << "   (rubble run CONFIG --resume)\n";
            if ( c.getBool( "spin.enabled" ) )
                std::cout << rubble::spinLimitsReport( s.diagnostics, c );
            return s.interrupted ? 130 : 0;
        }
        if ( *info )
        {
            rubble::printFileInfo( info_file, std::cout, info_config );
            return 0;
        }
        if ( *config )
        {
            if ( !check_file.empty() )
            {
                std::cout << rubble::Config::fromFile( check_file ).resolvedToml();
                return 0;
            }
            if ( markdown )
                std::cout << rubble::Config::markdownReference();
            else if ( defaults )
                std::cout << rubble::Config::defaultsToml();
            else
                for ( const auto& k : rubble::configSchema() )
                    std::cout << k.name << " = " << rubble::formatConfigValue( k.default_value ) << "    # "
                              << k.acceptedText() << "\n";
            return 0;
        }
        if ( *version )
        {
            initKokkos();
            std::cout << "rubble " << rubble::kVersion << " (" << rubble::kGitDescribe << ")\n";
            Kokkos::print_configuration( std::cout, false );
            return 0;
        }
        if ( *build )
        {
            initKokkos();
            rubble::Config c = rubble::Config::fromFile( build_config );
            for ( const auto& o : build_overrides )
                c.set( o );
            const auto r = rubble::buildPile( c, build_quiet );
            std::cout << rubble::PileSummary::markdownHeader() << r.summary.markdownRow() << "built in " << r.wall_s
                      << " s wall\n  pile    " << r.output << "   (runs start from it: initial.kind = \"file\")\n"
                      << "  report  " << r.report << "\n";
            return 0;
        }
        if ( *theory )
        {
            std::string csv = "phi_deg,kappa_upper,kappa_lower\n";
            std::cout << "phi (deg)  kappa_upper (Drucker-Prager, volume average)  kappa_lower (elastic centre, nu = "
                      << theory_nu << ")\n";
            for ( double phi = phi_min; phi <= phi_max + 1e-9; phi += phi_step )
            {
                const double rad = phi * 3.14159265358979323846 / 180.0;
                const double up = rubble::kappaUpperDruckerPrager( rad ),
                             lo = rubble::kappaLowerCentreYield( rad, theory_nu );
                char row[160];
                std::snprintf( row, sizeof row, "%9.2f  %10.6f  %10.6f\n", phi, up, lo );
                std::cout << row;
                std::snprintf( row, sizeof row, "%.6g,%.10g,%.10g\n", phi, up, lo );
                csv += row;
            }
            if ( !theory_csv.empty() )
            {
                rubble::writeTextFileAtomic( theory_csv, csv );
                std::cout << "written " << theory_csv << "\n";
            }
            return 0;
        }
        if ( *study )
            return rubble::runStudyCommand( study_opt, std::cout );
        if ( *shape )
        {
            initKokkos();
            rubble::runShapeCommand( shape_opt, std::cout );
            return 0;
        }
    }
    catch ( const rubble::InputError& e )
    {
        std::cerr << "rubble: error: " << e.what() << "\n";
        return 2;
    }
    catch ( const rubble::IoError& e )
    {
        std::cerr << "rubble: error: " << e.what() << "\n";
        return 2;
    }
    catch ( const rubble::RunError& e )
    {
        std::cerr << "rubble: run stopped: " << e.what() << "\n";
        return 4;
    }
    catch ( const std::filesystem::filesystem_error& e )
    {
        // A folder that is a file, a path that cannot be written: the user's input (issue 15 item 4).
        std::cerr << "rubble: error: " << e.code().message() << ": '" << e.path1().string() << "'"
                  << ( e.path2().empty() ? "" : " -> '" + e.path2().string() + "'" ) << "\n";
        return 2;
    }
    catch ( const std::bad_alloc& )
    {
        std::cerr << "rubble: error: out of memory (the configuration asks for more than this machine has; fewer "
                     "particles, or a machine with more memory)\n";
        return 3;
    }
    catch ( const std::exception& e )
    {
        std::cerr << "rubble: internal error: " << e.what() << " (please report it with the command line)\n";
        return 3;
    }
    catch ( ... )
    {
        std::cerr << "rubble: internal error: unknown exception (please report it with the command line)\n";
        return 3;
    }
    return 0;
}
