// rubble: soft-sphere DEM for self-gravitating rubble piles. The entry point only wires the
// subcommands (each in its own <Name>Command.cpp, see Subcommand.hpp) and turns every exception
// into one "rubble: ..." line and the documented exit code (README "Exit codes").
#include "Subcommand.hpp"

#include "core/Comm.hpp"
#include "core/CpuBudget.hpp"
#include "core/Error.hpp"
#include "core/app/pile/RubbleConfigSchema.hpp"

#include <CLI/CLI.hpp>
#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <new>
#include <string>
#include <thread>
#include <type_traits>
#include <vector>

#include <unistd.h>
#if defined( __GLIBC__ )
#include <malloc.h>
#endif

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

// The value of a --kokkos-threads= / --kokkos-num-threads= argument; nullptr for any other.
const char* threadsValueOf( const char* arg )
{
    for ( const char* key : { "--kokkos-threads=", "--kokkos-num-threads=" } )
        if ( std::strncmp( arg, key, std::strlen( key ) ) == 0 )
            return arg + std::strlen( key );
    return nullptr;
}

// --kokkos-threads / --kokkos-num-threads: a whole number from 1 to the hardware threads (issue 15
// item 5: 0 crashed in the first scan, 999 inside Kokkos, -3 and abc aborted). Empty: all valid.
std::string badKokkosThreads( const std::vector<char*>& kokkos_args )
{
    for ( std::size_t i = 1; i < kokkos_args.size(); ++i )
    {
        const char* v = threadsValueOf( kokkos_args[i] );
        if ( v == nullptr )
            continue;
        const unsigned hw = std::max( 1u, std::thread::hardware_concurrency() );
        char* end = nullptr;
        const long n = *v == '\0' ? 0 : std::strtol( v, &end, 10 );
        if ( *v == '\0' || *end != '\0' || n < 1 || n > long( hw ) )
            return std::string( kokkos_args[i] ) + ": accepted: a whole number of threads from 1 to " +
                   std::to_string( hw ) + " (this machine's hardware threads)";
    }
    return "";
}

// The host threads the user chose: --kokkos-threads (the last one counts), else OMP_NUM_THREADS;
// 0 where neither says.
int chosenHostThreads( const std::vector<char*>& kokkos_args )
{
    for ( std::size_t i = kokkos_args.size(); i-- > 1; )
        if ( const char* v = threadsValueOf( kokkos_args[i] ) )
            return std::atoi( v );
    if ( const char* env = std::getenv( "OMP_NUM_THREADS" ); env != nullptr && std::atoi( env ) > 0 )
        return std::atoi( env );
    return 0;
}

// The host threads Kokkos will start: the chosen ones, else the usable cores.
int plannedHostThreads( const std::vector<char*>& kokkos_args )
{
    const int chosen = chosenHostThreads( kokkos_args );
    return chosen > 0 ? chosen : rubble::usableCores();
}

// Where neither --kokkos-threads nor OMP_NUM_THREADS chooses, and this process's control group
// allows less CPU time than the CPUs it may run on (a container's `--cpus`), the threads that the
// limit allows: OpenMP would start one per CPU of the mask, each waiting at every barrier for the
// time the others used up. 0 where nothing needs choosing.
int threadsForCpuLimit( const std::vector<char*>& kokkos_args )
{
    if ( chosenHostThreads( kokkos_args ) > 0 )
        return 0;
    const cpu_set_t cpus = rubble::processCpus();
    const int usable = rubble::usableCores();
    return CPU_COUNT( &cpus ) > usable ? usable : 0;
}

// Runs the chosen subcommand; every exception becomes one line and an exit code.
int runCaught( const rubble::Subcommand& command, const std::function<void()>& init_kokkos )
{
    try
    {
        if ( command.needs_kokkos )
            init_kokkos();
        return command.action();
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
}

// Ranks other than 0 print nothing: every rank runs the same steps and would print the same lines,
// errors included (only rank 0 writes files). RUBBLE_ALL_RANKS_PRINT=1 lets every rank print.
void quietOtherRanks()
{
    if ( rubble::Comm::world().rank() == 0 || std::getenv( "RUBBLE_ALL_RANKS_PRINT" ) != nullptr )
        return;
    std::fflush( stderr );
    if ( FILE* null = std::fopen( "/dev/null", "w" ) )
    {
        dup2( fileno( null ), 1 );
        dup2( fileno( null ), 2 );
        std::fclose( null );
    }
}

// The subcommand with its errors caught. On several ranks an error ends every rank (a rank that
// stopped alone would leave the others waiting in a collective); MPI is finalised after a normal end.
int runGuarded( const rubble::Subcommand& command, const std::function<void()>& init_kokkos )
{
    std::function<void()> init = init_kokkos;
    if ( command.uses_mpi )
        init = [&]
        {
            init_kokkos(); // first: it may start the program again (the wait policy)
            rubble::Comm::initialise( nullptr, nullptr );
            quietOtherRanks();
        };
    const int code = runCaught( command, init );
    if ( command.uses_mpi && rubble::Comm::world().parallel() && code != 0 && code != 130 )
    {
        std::fflush( nullptr );
        rubble::Comm::abortAll( code );
    }
    if ( command.uses_mpi )
        rubble::Comm::finalise();
    return code;
}
} // namespace

int main( int argc, char* argv[] )
{
#if defined( __GLIBC__ )
    // Arrays of 1 MiB and more come from the system and go back to it when freed. glibc's adaptive
    // threshold would put arrays of up to 32 MiB that a list rebuild frees (the cell list, the
    // carried history) on the heap and keep them resident beside the next ones: +43 B per particle
    // after every other rebuild of the 980k bed (docs/performance.md, "Memory").
    mallopt( M_MMAP_THRESHOLD, 1 << 20 );
#endif
    rubble::installRubbleConfigSchema();
    // --kokkos-* arguments go to Kokkos, which is initialised only by the subcommands that compute.
    std::vector<char*> kokkos_args{ argv[0] }, cli_args;
    for ( int i = 0; i < argc; ++i )
        ( i > 0 && std::string( argv[i] ).rfind( "--kokkos-", 0 ) == 0 ? kokkos_args : cli_args ).push_back( argv[i] );
    if ( const std::string bad = badKokkosThreads( kokkos_args ); !bad.empty() )
    {
        std::cerr << "rubble: error: " << bad << "\n";
        return 2;
    }
    std::string limited_threads; // (kokkos_args points into it)
    std::unique_ptr<Kokkos::ScopeGuard> kokkos;
    auto init_kokkos = [&]
    {
        constexpr bool host = std::is_same_v<Kokkos::DefaultHostExecutionSpace, Kokkos::DefaultExecutionSpace>;
        if ( const int n = host ? threadsForCpuLimit( kokkos_args ) : 0; n > 0 )
        {
            const cpu_set_t cpus = rubble::processCpus();
            std::fprintf( stderr,
                          "rubble: note: the CPU limit of this process's control group allows %d core(s) of the %d "
                          "CPUs it may run on: %d thread(s) (--kokkos-threads or OMP_NUM_THREADS chooses)\n",
                          n, CPU_COUNT( &cpus ), n );
            limited_threads = "--kokkos-threads=" + std::to_string( n );
            kokkos_args.push_back( limited_threads.data() );
            setenv( "OMP_NUM_THREADS", std::to_string( n ).c_str(), 1 ); // (a restart below starts with it)
        }
        // Threads that share their cores with busy processes sleep at barriers instead of spinning
        // (issue 18 item 7). libgomp reads OMP_WAIT_POLICY when it is loaded, before main, so a
        // policy chosen here takes effect by starting this program again with it set (nothing has
        // been read or written yet; the variable is set now, so the second start goes straight on).
        if ( host && !rubble::chooseWaitPolicy( plannedHostThreads( kokkos_args ) ).empty() )
        {
            rubble::allowCpus( rubble::processCpus() ); // (not only the CPU libgomp bound this thread to)
            execv( "/proc/self/exe", argv );            // returns only if it failed: go on with the default
        }
        int kokkos_argc = static_cast<int>( kokkos_args.size() );
        kokkos = std::make_unique<Kokkos::ScopeGuard>( kokkos_argc, kokkos_args.data() );
    };

    CLI::App app( kDescription, "rubble" );
    app.footer( kExamples );
    app.require_subcommand( 1 );
    const std::vector<rubble::Subcommand> commands{ rubble::addRunCommand( app ),    rubble::addBuildCommand( app ),
                                                    rubble::addStudyCommand( app ),  rubble::addShapeCommand( app ),
                                                    rubble::addTheoryCommand( app ), rubble::addInfoCommand( app ),
                                                    rubble::addConfigCommand( app ), rubble::addVersionCommand( app ) };
    try
    {
        app.parse( static_cast<int>( cli_args.size() ), cli_args.data() );
    }
    catch ( const CLI::ParseError& e )
    {
        // --help and --version print and exit 0; every misuse of the command line is bad input (2).
        return app.exit( e ) == 0 ? 0 : 2;
    }
    for ( const auto& command : commands )
        if ( *command.cli )
            return runGuarded( command, init_kokkos );
    return 0;
}
