// contact.force_sum = "scatter" (contact/ContactForces.hpp, "Force sums"): the partner terms added at
// once to the rows of fixed owner groups give the gather's forces, torques and contact counts to
// round-off at every step (so the rows are all read and left zeroed by each gather), with the
// lanes and one by one; two scatter runs give the same bits, also where one rebuilds its list every
// third step (the sum order does not depend on the list: a restart, which rebuilds it, gives an
// uninterrupted run's bits), and also on one thread (Serial) against the test's threads (the groups
// go to the threads as they come free, but each group's sums are its own); and the per-pair forces
// of the stress analysis are there only where they were asked for. The groups are of even cost
// and a checkpoint's are checked before they are taken.
#include "ContactRig.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

using namespace rubble;
using namespace rubble::test;

namespace
{
struct Sums
{
    HostState state;
    std::vector<int> count;
};

Sums sumsOf( const ContactRig& rig )
{
    Sums s{ rig.host(), {} };
    auto c = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), rig.solver.contactCount() );
    for ( Index i = 0; i < s.state.numOwned(); ++i )
        s.count.push_back( c( i ) );
    return s;
}

// Largest |a - b| over the particles' forces and torques, relative to the largest |a|.
double relativeDifference( const HostState& a, const HostState& b )
{
    double diff = 0, scale = 0;
    for ( Index i = 0; i < a.numOwned(); ++i )
        for ( int d = 0; d < 3; ++d )
        {
            diff = std::max( { diff, std::abs( a.force( i, d ) - b.force( i, d ) ),
                               std::abs( a.torque( i, d ) - b.torque( i, d ) ) } );
            scale = std::max( { scale, std::abs( a.force( i, d ) ), std::abs( a.torque( i, d ) ) } );
        }
    return diff / scale;
}
} // namespace

TEST( ForceSum, ScatterGivesTheGathersForcesToRoundOff )
{
    // The falling clump of ContactLanes.LanesGiveTheOneByOneKernelsTrajectory: pairs and walls, new
    // and ended contacts; a wide skin, so that most slots are apart (sorted lanes, weighed gather).
    HostState h = polydisperse( 300, 0.5, 1.0, 12.0, 5 );
    ContactParams p;
    p.material.k_n = 1e7;
    p.skin = 0.3;
    p.walls = { Wall::plane( Vec3(), Vec3( 0, 0, 1 ) ), Wall::plane( Vec3(), Vec3( 1, 0, 0 ) ),
                Wall::plane( Vec3(), Vec3( 0, 1, 0 ) ), Wall::plane( Vec3( 12, 0, 0 ), Vec3( -1, 0, 0 ) ) };
    const Vec3 g( 0, 0, -9.81 );
    for ( bool lanes : { true, false } )
    {
        p.lanes = lanes;
        ContactParams ps = p;
        ps.scatter = true;
        ContactParams rebuilt = ps;
        rebuilt.rebuild_every_steps = 3;
        ContactRig gather( h, p, g ), scatter( h, ps, g ), again( h, rebuilt, g );
        double worst = 0;
        std::size_t touching = 0;
        for ( int k = 0; k < 300; ++k )
        {
            gather.step( 2e-4 );
            scatter.step( 2e-4 );
            again.step( 2e-4 );
            const Sums a = sumsOf( gather ), b = sumsOf( scatter ), c = sumsOf( again );
            worst = std::max( worst, relativeDifference( a.state, b.state ) );
            ASSERT_EQ( a.count, b.count ) << "contacts per particle, step " << k << ", lanes " << lanes;
            ASSERT_EQ( relativeDifference( b.state, c.state ), 0.0 ) << "scatter, rebuilt lists, step " << k;
            touching = std::max( touching, scatter.solver.stats().pair_contacts );
        }
        EXPECT_LT( worst, 1e-10 ) << "lanes " << lanes;
        EXPECT_GT( touching, 50u );
        EXPECT_GT( again.solver.stats().builds, 90u );
        expectSameTrajectory( scatter.host(), again.host(), "scatter, a list rebuilt every third step" );
    }
}

TEST( ForceSum, ScatterKeepsThePairForcesOnlyWhereAsked )
{
    HostState h = polydisperse( 200, 0.5, 1.0, 8.0, 9 );
    ContactParams p;
    p.material.k_n = 1e7;
    ContactRig gather( h, p );
    p.scatter = true;
    ContactRig kept( h, p );
    p.keep_pair_forces = false;
    ContactRig dropped( h, p );
    const auto a = gather.solver.exportPairForces(), b = kept.solver.exportPairForces();
    ASSERT_GT( a.i.size(), 20u );
    ASSERT_EQ( a.i, b.i );
    ASSERT_EQ( a.j, b.j );
    EXPECT_EQ( a.force_i, b.force_i ) << "the same law on the same state: the same per-pair forces";
    EXPECT_THROW( dropped.solver.exportPairForces(), std::logic_error );
}

#if defined( KOKKOS_ENABLE_SERIAL )
TEST( ForceSum, ScatterGivesTheSameBitsOnOneThreadAsOnMany )
{
    // A clump big enough that every group has owners and pairs across groups (outside partners' rows),
    // with the threads of the test's space (2 on CI) against Kokkos::Serial.
    HostState h = polydisperse( 2000, 0.5, 1.0, 26.0, 11 );
    ContactParams p;
    p.material.k_n = 1e7;
    p.skin = 0.3;
    p.scatter = true;
    p.keep_pair_forces = false;
    p.walls = { Wall::plane( Vec3(), Vec3( 0, 0, 1 ) ) };
    const Vec3 g( 0, 0, -9.81 );
    ContactRig many( h, p, g );
    BasicContactRig<Kokkos::Serial> one( h, p, g );
    if ( ExecSpace().concurrency() < 2 )
        GTEST_SKIP() << "the test's space runs one thread: nothing to compare";
    for ( int k = 0; k < 100; ++k )
    {
        many.step( 2e-4 );
        one.step( 2e-4 );
        ASSERT_EQ( relativeDifference( many.host(), one.host() ), 0.0 ) << "step " << k;
    }
    EXPECT_GT( many.solver.stats().pair_contacts, 1000u );
    expectSameTrajectory( many.host(), one.host(), "scatter, Serial against the test's threads" );
}
#endif

TEST( ForceSum, ScatterHandlesFewerParticlesThanGroups )
{
    // 1 to 11 spheres in a touching row (some scatter groups empty, a group of one, no pairs at
    // all): the scatter gives the gather's forces, torques and counts to round-off. The ids ascend
    // or descend along the row, so that each pair's owner (the smaller id) comes before or after its
    // partner in the order: the rows other groups give a particle lie below or above its own.
    for ( Index n : { 1, 2, 3, 5, 8, 11 } )
        for ( bool descending : { false, true } )
        {
            HostState h = spheres( n, 0.5, 1.0 );
            for ( Index i = 0; i < n; ++i )
            {
                h.id( i ) = descending ? n - i : i;
                h.x( i, 0 ) = 0.999 * double( i );
                h.v( i, 1 ) = 0.01 * double( i % 3 );
                h.omega( i, 2 ) = 0.1 * double( i % 2 );
            }
            ContactParams p;
            p.material.k_n = 1e4;
            ContactRig gather( h, p );
            p.scatter = true;
            p.keep_pair_forces = false;
            ContactRig scatter( h, p );
            for ( int k = 0; k < 20; ++k ) // (1 ms: they stay pressed together)
            {
                gather.step( 5e-5 );
                scatter.step( 5e-5 );
            }
            const Sums a = sumsOf( gather ), b = sumsOf( scatter );
            EXPECT_EQ( a.count, b.count ) << n << " spheres";
            if ( n > 1 )
            {
                EXPECT_LT( relativeDifference( a.state, b.state ), 1e-12 ) << n << " spheres";
            }
            EXPECT_EQ( gather.solver.stats().pair_contacts, std::size_t( n - 1 ) ) << n << " spheres";
        }
}

// The scatter's owner groups (NeighbourList.hpp ScatterGroups::balanced): ascending from 0 to the
// owner count, each group's cost (an owner 1, a slot 2) within one owner's cost of an eighth of the
// total, on a list whose first half of owners holds all the slots (equal owner counts would give
// the first four groups 21 times the cost of the last four).
TEST( ForceSum, ScatterGroupsAreOfEvenCost )
{
    const Index n = 800;
    Kokkos::View<Index*, Kokkos::HostSpace> own( "own", n + 1 );
    for ( Index i = 0; i < n; ++i )
        own( i + 1 ) = own( i ) + ( i < n / 2 ? 10 : 0 );
    const ScatterGroups g = ScatterGroups::balanced( own, n );
    ASSERT_TRUE( g.cover( n ) );
    EXPECT_FALSE( g.cover( n + 1 ) );
    const double total = double( n ) + 2.0 * double( own( n ) ), largest_owner = 1.0 + 2.0 * 10.0;
    for ( int k = 0; k < kScatterGroups; ++k )
    {
        ASSERT_LE( g.start[k], g.start[k + 1] ) << "group " << k;
        const double cost =
            double( g.start[k + 1] - g.start[k] ) + 2.0 * double( own( g.start[k + 1] ) - own( g.start[k] ) );
        EXPECT_NEAR( cost, total / kScatterGroups, largest_owner ) << "group " << k;
        for ( Index i = g.start[k]; i < g.start[k + 1]; ++i )
            ASSERT_EQ( g.of( i ), k ) << "owner " << i;
    }
    EXPECT_EQ( g.start[0], 0u );
}

// A checkpoint's groups that are not 9 ascending whole numbers from 0 are refused, naming where
// they came from; good ones are taken (and given back as they were).
TEST( ForceSum, ScatterGroupsFromACheckpointAreChecked )
{
    ContactParams p;
    p.scatter = true;
    ContactSolver<ExecSpace> solver( p );
    const std::vector<double> good = { 0, 3, 3, 7, 9, 12, 15, 18, 20 };
    for ( const std::vector<double>& bad : std::vector<std::vector<double>>{ { 0, 3, 2, 7, 9, 12, 15, 18, 20 },
                                                                             { 1, 3, 3, 7, 9, 12, 15, 18, 20 },
                                                                             { 0, 3, 3.5, 7, 9, 12, 15, 18, 20 },
                                                                             { 0, 3, 7, 9, 12, 15, 18, 20 },
                                                                             { 0, -1, 3, 7, 9, 12, 15, 18, 20 } } )
    {
        try
        {
            solver.setScatterGroups( bad, "'cp.h5' /checkpoint/modules/contact_scatter_groups" );
            ADD_FAILURE() << "accepted a bad set";
        }
        catch ( const std::runtime_error& e )
        {
            EXPECT_NE( std::string( e.what() ).find( "'cp.h5' /checkpoint/modules/contact_scatter_groups" ),
                       std::string::npos )
                << e.what();
            EXPECT_NE( std::string( e.what() ).find( "ascending" ), std::string::npos ) << e.what();
        }
    }
    EXPECT_TRUE( solver.scatterGroups().empty() ); // (no list built: none chosen)
    // Good ones are kept through the first evaluation (not chosen again from its list).
    solver.setScatterGroups( good, "test" );
    HostState h = spheres( 20, 0.5, 1.0 );
    for ( Index i = 0; i < 20; ++i )
        h.x( i, 0 ) = 0.999 * double( i );
    auto state = copyState<MemSpace>( h );
    Kokkos::View<double*[3], MemSpace> v_pred( "v_pred", 20 ), w_pred( "w_pred", 20 );
    solver.addForces( ExecSpace(), state, v_pred, w_pred, 0.0, 0.0 );
    EXPECT_EQ( solver.scatterGroups(), good );
    EXPECT_EQ( solver.stats().pair_contacts, 19u );
}
