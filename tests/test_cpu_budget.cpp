// Threads against cores (issue 18 item 7): the run's warning and the study's job slots.
#include "core/CpuBudget.hpp"

#include "TestHelpers.hpp"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

using namespace rubble;

TEST( CpuBudget, WarnsWhenThreadsAndOtherProcessesExceedTheCores )
{
    EXPECT_EQ( oversubscriptionWarning( 2, 2, 0 ), "" ); // an idle 2-core machine
    EXPECT_EQ( oversubscriptionWarning( 1, 2, 1 ), "" ); // one thread never waits at a barrier
    EXPECT_EQ( oversubscriptionWarning( 2, 4, 2 ), "" );
    EXPECT_EQ( oversubscriptionWarning( 2, 2, -1 ), "" ); // load unknown
    const std::string busy = oversubscriptionWarning( 2, 2, 1 );
    EXPECT_NE( busy.find( "1 other runnable process(es)" ), std::string::npos ) << busy;
    EXPECT_NE( busy.find( "--kokkos-threads=1" ), std::string::npos ) << busy;
    const std::string over = oversubscriptionWarning( 16, 2, 0 );
    EXPECT_NE( over.find( "16 threads on 2 usable core(s)" ), std::string::npos ) << over;
    EXPECT_NE( over.find( "--kokkos-threads=2" ), std::string::npos ) << over;
}

TEST( CpuBudget, StudyJobsNeverNeedMoreCoresThanThereAre )
{
    EXPECT_EQ( jobSlotsThatFit( 2, 1, 2 ), 2 );
    EXPECT_EQ( jobSlotsThatFit( 2, 2, 2 ), 1 );
    EXPECT_EQ( jobSlotsThatFit( 8, 2, 16 ), 8 );
    EXPECT_EQ( jobSlotsThatFit( 8, 3, 16 ), 5 );
    EXPECT_EQ( jobSlotsThatFit( 1, 16, 2 ), 1 ); // one job always runs
    EXPECT_GE( usableCores(), 1 );
}

// Threads that do not fit beside the other runnable processes sleep at barriers (OMP_WAIT_POLICY =
// passive: 2.4x faster than spinning in the measurement of docs/performance.md); threads that fit
// keep the runtime's default.
TEST( CpuBudget, PassiveWaitOnlyWhereTheCoresAreShared )
{
    EXPECT_EQ( waitPolicyFor( 2, 2, 0 ), "" );
    EXPECT_EQ( waitPolicyFor( 1, 2, 3 ), "" ); // one thread has no barrier to wait at
    EXPECT_EQ( waitPolicyFor( 2, 4, 2 ), "" );
    EXPECT_EQ( waitPolicyFor( 2, 2, -1 ), "" ); // load unknown: the default
    EXPECT_EQ( waitPolicyFor( 2, 2, 1 ), "passive" );
    EXPECT_EQ( waitPolicyFor( 16, 2, 0 ), "passive" );
}

// A process started under OMP_PROC_BIND=true (as Kokkos's start-up warning advises) still counts
// every core it was given. libgomp binds the initial thread to its first place when it loads,
// before main, so the affinity mask then holds one CPU: counted from it, `rubble run --kokkos-threads=2`
// warned "2 threads on 1 usable core(s)", chose passive waiting and started itself again with that
// one CPU (both threads on it: 2.2x slower on 2 cores), and `rubble study -j 2` ran one job, its
// children inheriting that CPU.
TEST( CpuBudget, ABoundProcessStillCountsTheCoresItWasGiven )
{
    if ( const char* expect = std::getenv( "RUBBLE_TEST_EXPECT_CPUS" ) ) // the child below
    {
        EXPECT_EQ( usableCores(), std::atoi( expect ) );
        allowCpus( processCpus() ); // what rubble does before it starts a program
        cpu_set_t now;
        ASSERT_EQ( sched_getaffinity( 0, sizeof now, &now ), 0 );
        EXPECT_EQ( CPU_COUNT( &now ), std::atoi( expect ) );
        return;
    }
    const int cores = usableCores();
    if ( cores < 2 )
        GTEST_SKIP() << "needs 2 usable CPUs to see a binding to one";
    const pid_t pid = fork();
    ASSERT_GE( pid, 0 );
    if ( pid == 0 )
    {
        setenv( "OMP_PROC_BIND", "true", 1 );
        setenv( "RUBBLE_TEST_EXPECT_CPUS", std::to_string( cores ).c_str(), 1 );
        execl( "/proc/self/exe", "test_cpu_budget",
               "--gtest_filter=CpuBudget.ABoundProcessStillCountsTheCoresItWasGiven", static_cast<char*>( nullptr ) );
        _exit( 127 );
    }
    int status = 0;
    ASSERT_EQ( waitpid( pid, &status, 0 ), pid );
    ASSERT_TRUE( WIFEXITED( status ) );
    EXPECT_EQ( WEXITSTATUS( status ), 0 )
        << "the child bound by OMP_PROC_BIND=true did not count " << cores << " cores (its output is above)";
}

// A container's CPU limit (`docker run --cpus=2` on a 64-core node: 64 CPUs in the affinity mask,
// 2 cores of time) counts as the cores a run may use; read from Linux's CPU bandwidth control.
TEST( CpuBudget, TheControlGroupsCpuLimitIsReadFromCgroupV1AndV2 )
{
    EXPECT_DOUBLE_EQ( cpuLimitFromCpuMax( "200000 100000\n" ), 2.0 );
    EXPECT_DOUBLE_EQ( cpuLimitFromCpuMax( "150000 100000" ), 1.5 );
    EXPECT_EQ( cpuLimitFromCpuMax( "max 100000\n" ), 0.0 ); // no limit
    EXPECT_EQ( cpuLimitFromCpuMax( "" ), 0.0 );             // no file
    EXPECT_DOUBLE_EQ( cpuLimitFromCfs( "400000\n", "100000\n" ), 4.0 );
    EXPECT_EQ( cpuLimitFromCfs( "-1\n", "100000\n" ), 0.0 ); // no limit
    EXPECT_EQ( cpuLimitFromCfs( "", "" ), 0.0 );

    // A fake /sys/fs/cgroup: v2, the limit on the parent of the process's group.
    const std::string root = test::freshDir( "cpu_budget/cgroup" );
    auto write = [&]( const std::string& path, const std::string& text )
    {
        std::filesystem::create_directories( std::filesystem::path( root + path ).parent_path() );
        std::ofstream( root + path ) << text;
    };
    write( "/job/cpu.max", "300000 100000\n" );
    write( "/job/step/cpu.max", "max 100000\n" );
    EXPECT_DOUBLE_EQ( cgroupCpuLimit( "0::/job/step\n", root ), 3.0 );
    EXPECT_EQ( cgroupCpuLimit( "0::/other\n", root ), 0.0 );
    // v1: the cpu controller's quota, the tightest of the group and its ancestors; other
    // controllers' lines are not read.
    write( "/cpu,cpuacct/docker/abc/cpu.cfs_quota_us", "200000\n" );
    write( "/cpu,cpuacct/docker/abc/cpu.cfs_period_us", "100000\n" );
    write( "/cpu,cpuacct/docker/cpu.cfs_quota_us", "800000\n" );
    write( "/cpu,cpuacct/docker/cpu.cfs_period_us", "100000\n" );
    EXPECT_DOUBLE_EQ( cgroupCpuLimit( "4:memory:/docker/abc\n2:cpu,cpuacct:/docker/abc\n", root ), 2.0 );
    EXPECT_EQ( cgroupCpuLimit( "4:memory:/docker/abc\n", root ), 0.0 );
    // This machine: whatever its limit, the cores counted never exceed the CPUs of the mask.
    const cpu_set_t mask = processCpus();
    EXPECT_LE( usableCores(), std::max( 1, CPU_COUNT( &mask ) ) );
}
