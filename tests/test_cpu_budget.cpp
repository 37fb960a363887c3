// Threads against cores (issue 18 item 7): the run's warning and the study's job slots.
#include "core/CpuBudget.hpp"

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
