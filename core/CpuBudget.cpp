#include "CpuBudget.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <thread>
#include <vector>

#include <sched.h>
#ifdef _OPENMP
#include <omp.h>
#endif

namespace rubble
{
cpu_set_t processCpus()
{
    cpu_set_t set;
    CPU_ZERO( &set );
#ifdef _OPENMP
    // Under OMP_PROC_BIND (true, spread, close, ...) libgomp binds the initial thread to its first
    // place when it loads, before main: the affinity mask then holds that place only, while the
    // places, computed from the mask the process was started with, still hold every CPU.
    if ( omp_get_proc_bind() != omp_proc_bind_false )
    {
        int any = 0;
        for ( int place = 0; place < omp_get_num_places(); ++place )
        {
            std::vector<int> ids( static_cast<std::size_t>( std::max( 0, omp_get_place_num_procs( place ) ) ) );
            if ( !ids.empty() )
                omp_get_place_proc_ids( place, ids.data() );
            for ( const int id : ids )
                if ( id >= 0 && id < CPU_SETSIZE )
                {
                    CPU_SET( id, &set );
                    ++any;
                }
        }
        if ( any > 0 )
            return set;
    }
#endif
    if ( sched_getaffinity( 0, sizeof set, &set ) != 0 )
        CPU_ZERO( &set );
    return set;
}

void allowCpus( const cpu_set_t& cpus )
{
    if ( CPU_COUNT( &cpus ) > 0 )
        sched_setaffinity( 0, sizeof cpus, &cpus ); // (a failure keeps the mask: nothing worse than before)
}

namespace
{
std::string readSmallFile( const std::string& path )
{
    std::ifstream in( path );
    std::string text, line;
    while ( std::getline( in, line ) )
        text += line + "\n";
    return text;
}

// A positive whole number at the start of `text` (after blanks); -1 for anything else ("max", "-1").
long long leadingCount( const std::string& text, std::size_t* used = nullptr )
{
    std::size_t i = text.find_first_not_of( " \t\n" );
    if ( i == std::string::npos || !std::isdigit( static_cast<unsigned char>( text[i] ) ) )
        return -1;
    long long v = 0;
    for ( ; i < text.size() && std::isdigit( static_cast<unsigned char>( text[i] ) ); ++i )
        v = v * 10 + ( text[i] - '0' );
    if ( used )
        *used = i;
    return v;
}
} // namespace

double cpuLimitFromCfs( const std::string& quota_us, const std::string& period_us )
{
    const long long q = leadingCount( quota_us ), p = leadingCount( period_us );
    return q > 0 && p > 0 ? double( q ) / double( p ) : 0.0;
}

double cpuLimitFromCpuMax( const std::string& cpu_max )
{
    std::size_t used = 0;
    const long long q = leadingCount( cpu_max, &used );
    if ( q <= 0 )
        return 0.0; // "max ...": no limit
    const long long p = leadingCount( cpu_max.substr( used ) );
    return p > 0 ? double( q ) / double( p ) : 0.0;
}

double cgroupCpuLimit( const std::string& proc_self_cgroup, const std::string& cgroup_root )
{
    // Lines "hierarchy:controllers:path": v2 is "0::/path", v1's CPU controller lists "cpu".
    double tightest = 0.0;
    auto consider = [&]( double limit )
    {
        if ( limit > 0 && ( tightest == 0.0 || limit < tightest ) )
            tightest = limit;
    };
    std::istringstream lines( proc_self_cgroup );
    for ( std::string line; std::getline( lines, line ); )
    {
        const auto a = line.find( ':' ), b = a == std::string::npos ? a : line.find( ':', a + 1 );
        if ( b == std::string::npos )
            continue;
        const std::string controllers = line.substr( a + 1, b - a - 1 );
        std::string path = line.substr( b + 1 );
        bool v1_cpu = false;
        {
            std::istringstream names( controllers );
            for ( std::string n; std::getline( names, n, ',' ); )
                v1_cpu = v1_cpu || n == "cpu";
        }
        if ( !controllers.empty() && !v1_cpu )
            continue;
        // The group and its ancestors (a limit set on a parent applies to its children).
        for ( ;; )
        {
            if ( controllers.empty() )
                consider( cpuLimitFromCpuMax( readSmallFile( cgroup_root + path + "/cpu.max" ) ) );
            else
                for ( const char* dir : { "/cpu", "/cpu,cpuacct", "/cpuacct,cpu" } )
                {
                    const std::string d = cgroup_root + dir + path;
                    consider( cpuLimitFromCfs( readSmallFile( d + "/cpu.cfs_quota_us" ),
                                               readSmallFile( d + "/cpu.cfs_period_us" ) ) );
                }
            if ( path.empty() || path == "/" )
                break;
            const auto slash = path.find_last_of( '/' );
            path = slash == 0 || slash == std::string::npos ? "/" : path.substr( 0, slash );
        }
    }
    return tightest;
}

double cgroupCpuLimit() { return cgroupCpuLimit( readSmallFile( "/proc/self/cgroup" ), "/sys/fs/cgroup" ); }

int usableCores()
{
    const cpu_set_t set = processCpus();
    int cores = CPU_COUNT( &set ) > 0 ? CPU_COUNT( &set )
                                      : static_cast<int>( std::max( 1u, std::thread::hardware_concurrency() ) );
    const double limit = cgroupCpuLimit();
    if ( limit > 0 )
        cores = std::min( cores, std::max( 1, static_cast<int>( std::floor( limit + 1e-9 ) ) ) );
    return cores;
}

namespace
{
int runnableNow()
{
    // "0.52 0.58 0.59 3/345 12345": the fourth field is running/total scheduling entities.
    std::ifstream in( "/proc/loadavg" );
    double l1, l5, l15;
    std::string running;
    if ( !( in >> l1 >> l5 >> l15 >> running ) )
        return -1;
    const auto slash = running.find( '/' );
    if ( slash == std::string::npos )
        return -1;
    try
    {
        return std::stoi( running.substr( 0, slash ) );
    }
    catch ( const std::exception& )
    {
        return -1;
    }
}
} // namespace

int otherRunnableProcesses()
{
    // The fewest of five looks 10 ms apart: a shell or a compiler that starts and ends at this
    // moment is not a competitor; a busy process is runnable in every look.
    int fewest = -1;
    for ( int look = 0; look < 5; ++look )
    {
        if ( look > 0 )
            std::this_thread::sleep_for( std::chrono::milliseconds( 10 ) );
        const int n = runnableNow();
        if ( n < 0 )
            return -1;
        fewest = fewest < 0 ? n : std::min( fewest, n );
    }
    return std::max( 0, fewest - 1 ); // this process is one of them
}

std::string oversubscriptionWarning( int threads, int cores, int others )
{
    if ( threads > cores )
        return std::to_string( threads ) + " threads on " + std::to_string( cores ) +
               " usable core(s): every parallel region waits for a descheduled thread (runs slow down many "
               "times over); use --kokkos-threads=" +
               std::to_string( cores ) + " or fewer";
    if ( others > 0 && threads > 1 && threads + others > cores )
        return std::to_string( others ) + " other runnable process(es) share the " + std::to_string( cores ) +
               " usable core(s) of these " + std::to_string( threads ) +
               " threads: a thread that is descheduled stalls every parallel region (a 2-thread run beside one "
               "busy process on 2 cores ran ~30x slower); use --kokkos-threads=" +
               std::to_string( std::max( 1, cores - others ) ) + " while they run";
    return "";
}

std::string waitPolicyFor( int threads, int cores, int others )
{
    return oversubscriptionWarning( threads, cores, others ).empty() ? "" : "passive";
}

std::string chooseWaitPolicy( int threads )
{
    if ( std::getenv( "OMP_WAIT_POLICY" ) != nullptr || threads <= 1 )
        return "";
    const std::string policy = waitPolicyFor( threads, usableCores(), otherRunnableProcesses() );
    if ( !policy.empty() )
        setenv( "OMP_WAIT_POLICY", policy.c_str(), 0 );
    return policy;
}

int jobSlotsThatFit( int requested, int threads, int cores )
{
    return std::max( 1, std::min( requested, cores / std::max( 1, threads ) ) );
}
} // namespace rubble
