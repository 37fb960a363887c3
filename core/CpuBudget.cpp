#include "CpuBudget.hpp"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>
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

int usableCores()
{
    const cpu_set_t set = processCpus();
    if ( CPU_COUNT( &set ) > 0 )
        return CPU_COUNT( &set );
    return static_cast<int>( std::max( 1u, std::thread::hardware_concurrency() ) );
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
