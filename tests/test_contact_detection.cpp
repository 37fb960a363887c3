// Contact detection and history: the neighbour list equals an O(N^2) search on polydisperse sets
// (radius ratio 8), history survives rebuilds, re-sorting and checkpoints, a pile turning as a
// rigid body keeps its list (and still finds every contact when it deforms), and the result does
// not depend on the execution space.
#include "ContactRig.hpp"

#include "analysis/BodyFrame.hpp"
#include "core/Random.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <set>
#include <vector>

using namespace rubble;
using namespace rubble::test;

namespace
{
std::set<std::pair<ParticleId, ParticleId>> touchingBruteForce( const HostState& h )
{
    std::set<std::pair<ParticleId, ParticleId>> out;
    for ( Index i = 0; i < h.numOwned(); ++i )
        for ( Index j = i + 1; j < h.numOwned(); ++j )
            if ( norm( load3( h.x, i ) - load3( h.x, j ) ) < h.radius( i ) + h.radius( j ) )
                out.insert( { std::min( h.id( i ), h.id( j ) ), std::max( h.id( i ), h.id( j ) ) } );
    return out;
}

std::size_t candidatesBruteForce( const HostState& h, double skin )
{
    std::size_t c = 0;
    for ( Index i = 0; i < h.numOwned(); ++i )
        for ( Index j = i + 1; j < h.numOwned(); ++j )
            c += norm( load3( h.x, i ) - load3( h.x, j ) ) < h.radius( i ) + h.radius( j ) + skin;
    return c;
}

std::set<std::pair<ParticleId, ParticleId>> touchingFound( const ContactSolver<ExecSpace>& s )
{
    std::set<std::pair<ParticleId, ParticleId>> out;
    const auto t = s.exportPairHistory();
    for ( std::size_t k = 0; k < t.size(); ++k )
        out.insert( { std::min( t.id_pair[2 * k], t.id_pair[2 * k + 1] ),
                      std::max( t.id_pair[2 * k], t.id_pair[2 * k + 1] ) } );
    return out;
}

ContactParams params( double k_n, double skin )
{
    ContactParams p;
    p.material.k_n = k_n;
    p.skin = skin;
    return p;
}
} // namespace

TEST( ContactDetection, NeighbourListEqualsBruteForceOnPolydisperseSets )
{
    for ( std::uint64_t seed : { 1u, 2u, 3u } )
    {
        // 4-32 m (PP1's ratio of 8), dense enough for many contacts; a few far-away particles test
        // the hashed grid (no dense array over the bounding box).
        HostState h = polydisperse( 1500, 4.0, 32.0, 400.0, seed );
        h.x( 0, 0 ) = 1e6;
        h.x( 1, 1 ) = -3e5;
        const double skin = 1.5;
        ContactRig rig( h, params( 1e8, skin ) );
        const auto expected = touchingBruteForce( h );
        EXPECT_GT( expected.size(), 100u );
        EXPECT_EQ( touchingFound( rig.solver ), expected ) << "seed " << seed;
        EXPECT_EQ( rig.solver.stats().candidate_pairs, candidatesBruteForce( h, skin ) ) << "seed " << seed;
        EXPECT_EQ( rig.solver.stats().pair_contacts, expected.size() );
    }
}

TEST( ContactDetection, HistorySurvivesRebuildsResortingAndCheckpoints )
{
    // Two spheres pressed together and sheared: the tangential spring loads up.
    HostState h = spheres( 3, 1.0, 1000.0 );
    h.x( 1, 0 ) = 1.999; // overlap 1 mm: 10 N at k = 1e4 N/m, they stay in contact
    h.x( 2, 0 ) = 50.0;  // a bystander, so that re-sorting really moves indices
    h.v( 1, 1 ) = 1e-3;
    h.omega( 1, 0 ) = 0.05; // spin about the line of centres: the twisting spring loads too
    h.id( 0 ) = 40;
    h.id( 1 ) = 10;
    h.id( 2 ) = 20;
    ContactRig rig( h, params( 1e4, 0.1 ) );
    for ( int s = 0; s < 20; ++s )
        rig.step( 1e-3 );
    ContactHistory before;
    ASSERT_TRUE( rig.solver.findPairHistory( 10, 40, before ) );
    ASSERT_GT( norm( before.delta_s ), 0.0 );
    const auto builds = rig.solver.stats().builds;

    // Reverse the particle order, invalidate, evaluate without advancing: the same springs.
    Kokkos::View<Index*, MemSpace> perm( "perm", 3 );
    auto ph = Kokkos::create_mirror_view( perm );
    ph( 0 ) = 2;
    ph( 1 ) = 1;
    ph( 2 ) = 0;
    Kokkos::deep_copy( perm, ph );
    rig.p.permute( ExecSpace(), perm );
    rig.solver.invalidate();
    ExecSpace space;
    zeroForces( space, rig.p );
    rig.solver.addForces( space, rig.p, rig.p.v, rig.p.omega, rig.t, 0.0 );
    EXPECT_EQ( rig.solver.stats().builds, builds + 1 );
    ContactHistory after;
    ASSERT_TRUE( rig.solver.findPairHistory( 10, 40, after ) );
    // Re-evaluating (dt = 0) re-applies the frame rotation, idempotent up to one rounding.
    EXPECT_NEAR( norm( after.delta_s - before.delta_s ), 0.0, 1e-14 * norm( before.delta_s ) );

    // Checkpoint round trip: a new solver seeded from the exported table gives the same forces.
    const HostState f1 = rig.host();
    ContactSolver<ExecSpace> fresh( params( 1e4, 0.1 ) );
    fresh.importHistory( rig.solver.exportPairHistory(), rig.solver.exportWallHistory() );
    zeroForces( space, rig.p );
    fresh.addForces( space, rig.p, rig.p.v, rig.p.omega, rig.t, 0.0 );
    const HostState f2 = rig.host();
    for ( Index i = 0; i < 3; ++i )
        for ( int d = 0; d < 3; ++d )
            EXPECT_EQ( f1.force( i, d ), f2.force( i, d ) );
    EXPECT_TRUE( fresh.exportPairHistory() == rig.solver.exportPairHistory() );

    // The twist is loaded (a spring about the line of centres), and a table with a column missing is
    // refused, not read past its end (older files without `twist` are completed by readSnapshot: test_snapshot).
    ASSERT_GT( std::abs( after.delta_t ), 0.0 );
    PairHistoryTable damaged = rig.solver.exportPairHistory();
    ASSERT_EQ( damaged.twist.size(), damaged.size() );
    damaged.twist.clear();
    ContactSolver<ExecSpace> refuses( params( 1e4, 0.1 ) );
    EXPECT_THROW( refuses.importHistory( damaged, rig.solver.exportWallHistory() ), std::invalid_argument );
}

namespace
{
// Writes x = R (x0 - p) + p + shift into the device state.
void placeRigidly( ContactRig& rig, const HostState& h0, const std::array<double, 9>& R, const Vec3& p,
                   const Vec3& shift )
{
    auto hx = Kokkos::create_mirror_view( rig.p.x );
    for ( Index i = 0; i < h0.numOwned(); ++i )
    {
        const Vec3 a = load3( h0.x, i ) - p;
        for ( int r = 0; r < 3; ++r )
            hx( i, r ) = R[3 * r] * a.x + R[3 * r + 1] * a.y + R[3 * r + 2] * a.z + p[r] + shift[r];
    }
    Kokkos::deep_copy( rig.p.x, hx );
}
} // namespace

TEST( ContactDetection, RigidMotionFitRecoversARotation )
{
    HostState h = polydisperse( 700, 1.0, 4.0, 60.0, 21 );
    Vec3View x0( "x0", h.numOwned() ), x( "x", h.numOwned() );
    const Vec3 u = Vec3( 0.3, -0.5, 0.8 ) * ( 1.0 / norm( Vec3( 0.3, -0.5, 0.8 ) ) );
    const std::array<double, 9> R = rotationMatrix( 1.1 * u ); // (analysis/BodyFrame: Rodrigues, rows)
    auto h0 = Kokkos::create_mirror_view( x0 );
    auto h1 = Kokkos::create_mirror_view( x );
    for ( Index i = 0; i < h.numOwned(); ++i )
        for ( int r = 0; r < 3; ++r )
        {
            h0( i, r ) = h.x( i, r ) + 1000.0; // far from the origin: the sums' reference point matters
            h1( i, r ) = R[3 * r] * h.x( i, 0 ) + R[3 * r + 1] * h.x( i, 1 ) + R[3 * r + 2] * h.x( i, 2 ) - 250.0 * r;
        }
    Kokkos::deep_copy( x0, h0 );
    Kokkos::deep_copy( x, h1 );
    RigidMotionFit<ExecSpace> fit;
    const RigidMotion m = fit.fit( ExecSpace(), x0, x, h.numOwned() );
    ASSERT_TRUE( m.valid );
    for ( int r = 0; r < 3; ++r )
        for ( int q = 0; q < 3; ++q )
            EXPECT_NEAR( m.R[r][q], R[3 * r + q], 1e-12 ) << r << q;
    EXPECT_LT( RigidMotionFit<ExecSpace>::maxResidual( ExecSpace(), x0, x, h.numOwned(), m ), 1e-9 );
    // One particle moved off the rigid motion by 0.5 m: the residual sees it (the others' fit is barely disturbed).
    h1( 17, 1 ) += 0.5;
    Kokkos::deep_copy( x, h1 );
    const RigidMotion m2 = fit.fit( ExecSpace(), x0, x, h.numOwned() );
    EXPECT_NEAR( RigidMotionFit<ExecSpace>::maxResidual( ExecSpace(), x0, x, h.numOwned(), m2 ), 0.5, 0.01 );
    // A planar set has no unique rotation: not valid (the plain test is used).
    for ( Index i = 0; i < h.numOwned(); ++i )
        h0( i, 2 ) = h1( i, 2 ) = 3.0;
    Kokkos::deep_copy( x0, h0 );
    Kokkos::deep_copy( x, h1 );
    EXPECT_FALSE( fit.fit( ExecSpace(), x0, x, h.numOwned() ).valid );
}

TEST( ContactDetection, ARigidlyTurningPileKeepsItsListAndFindsEveryContactWhenItDeforms )
{
    // A dense polydisperse clump (no walls) turned and moved as a rigid body through 1.2 rad, its
    // far side sweeping ~40 m through a skin of 0.3 m: pair distances do not change, so the first
    // list stays complete and is never rebuilt (the plain displacement test rebuilt it at every
    // step here).
    HostState h = polydisperse( 800, 0.5, 2.0, 22.0, 4 );
    const double skin = 0.3;
    ContactRig rig( h, params( 1e6, skin ) );
    const auto expected = touchingBruteForce( h );
    ASSERT_GT( expected.size(), 200u );
    const std::size_t builds0 = rig.solver.stats().builds;
    const Vec3 u = Vec3( 1.0, 2.0, 2.0 ) * ( 1.0 / 3.0 ), pivot( 10.0, -4.0, 7.0 );
    for ( int k = 1; k <= 60; ++k )
    {
        placeRigidly( rig, h, rotationMatrix( 0.02 * k * u ), pivot, Vec3( 0.05 * k, 0.0, -0.02 * k ) );
        rig.forces( 0.0 );
        ASSERT_EQ( touchingFound( rig.solver ), expected ) << "frame " << k;
    }
    EXPECT_EQ( rig.solver.stats().builds, builds0 );

    // The same turn with every particle also jittered off the rigid motion (up to 0.06 m per
    // frame, random directions, accumulating): the list must be rebuilt in time and find exactly
    // the contacts of an O(N^2) search at every frame.
    Random rng( 77 );
    HostState moved = h;
    for ( int k = 1; k <= 60; ++k )
    {
        for ( Index i = 0; i < moved.numOwned(); ++i )
            for ( int d = 0; d < 3; ++d )
                moved.x( i, d ) += rng.uniform( -0.035, 0.035 );
        placeRigidly( rig, moved, rotationMatrix( 0.02 * k * u ), pivot, Vec3() );
        rig.forces( 0.0 );
        ASSERT_EQ( touchingFound( rig.solver ), touchingBruteForce( rig.host() ) ) << "jittered frame " << k;
    }
    EXPECT_GT( rig.solver.stats().builds, builds0 + 1 );
}

TEST( ContactDetection, OneSphereFlyingThroughTheSkinKeepsTheListTwiceAsLong )
{
    // A pile turning rigidly while one surface sphere (lifted off, as at T_c1) flies into the
    // pile at 0.04 m per frame through a skin of 0.3 m. Two spheres approach by at most the sum of
    // their displacements, so the list lasts until that one sphere has moved a whole skin (the
    // sum of the two largest movers), not half of it (twice the largest): <= 1.2/0.3 + 1 builds
    // over 30 frames where the old bound needed ~8 (and with the flyer's clearance, the next test,
    // fewer still; at least one, since the flyer lands on spheres the first list lacks). Every frame
    // finds exactly the contacts of an O(N^2) search, including the flyer's as it lands on the others.
    HostState h = polydisperse( 800, 0.5, 2.0, 22.0, 4 );
    const double skin = 0.3;
    ContactRig rig( h, params( 1e6, skin ) );
    Vec3 centroid;
    for ( Index i = 0; i < h.numOwned(); ++i )
        centroid += ( 1.0 / h.numOwned() ) * load3( h.x, i );
    Index flyer = 0;
    for ( Index i = 0; i < h.numOwned(); ++i )
        if ( norm( load3( h.x, i ) - centroid ) > norm( load3( h.x, flyer ) - centroid ) )
            flyer = i;
    const Vec3 inwards = ( 1.0 / norm( centroid - load3( h.x, flyer ) ) ) * ( centroid - load3( h.x, flyer ) );
    const std::size_t builds0 = rig.solver.stats().builds;
    const Vec3 u = Vec3( 1.0, 2.0, 2.0 ) * ( 1.0 / 3.0 ), pivot( 10.0, -4.0, 7.0 );
    HostState moved = h;
    std::size_t flyer_contacts = 0;
    for ( int k = 1; k <= 30; ++k )
    {
        store3( moved.x, flyer, load3( moved.x, flyer ) + 0.04 * inwards );
        placeRigidly( rig, moved, rotationMatrix( 0.02 * k * u ), pivot, Vec3( 0.05 * k, 0.0, -0.02 * k ) );
        rig.forces( 0.0 );
        const auto expected = touchingBruteForce( rig.host() );
        ASSERT_EQ( touchingFound( rig.solver ), expected ) << "frame " << k;
        flyer_contacts = 0;
        for ( const auto& [a, b] : expected )
            flyer_contacts += ( a == h.id( flyer ) || b == h.id( flyer ) ) ? 1 : 0;
    }
    EXPECT_GT( flyer_contacts, 0u ) << "the flyer must have landed on the pile";
    EXPECT_GE( rig.solver.stats().builds, builds0 + 1 );
    EXPECT_LE( rig.solver.stats().builds, builds0 + 5 );
}

TEST( ContactDetection, SpheresFlyingFarFromThePileKeepTheListForTheirClearance )
{
    // A pile turning rigidly while five of its spheres fly at 0.05-0.1 m per frame, far from it
    // (as shed spheres do past T_c1), through a skin of 0.3 m: two outwards for ever, two towards
    // each other until they touch, one onto the pile. The two-largest test rebuilds about every
    // 1.5 frames here; with a clearance per flyer (FlyerClearance.hpp) the list lasts until a
    // flyer's own gap is used up. Every frame finds exactly the contacts of an O(N^2) search, so a
    // clearance that missed the flyer-flyer or the flyer-pile pairs fails here.
    HostState h = polydisperse( 800, 0.5, 2.0, 22.0, 4 );
    const double skin = 0.3;
    const double rc = h.radius( 2 ), rd = h.radius( 3 );
    const std::array<Vec3, 5> start = { Vec3( 41.0, 11.0, 11.0 ), Vec3( 11.0, 41.0, 11.0 ),
                                        Vec3( 10.0 - rc, 11.0, 41.0 ), Vec3( 12.0 + rd, 11.0, 41.0 ),
                                        Vec3( -4.0, 11.0, 11.0 ) };
    std::array<Vec3, 5> step = { Vec3( 0.1, 0.0, 0.0 ), Vec3( 0.0, 0.1, 0.0 ), Vec3( 0.05, 0.0, 0.0 ),
                                 Vec3( -0.05, 0.0, 0.0 ), Vec3( 0.1, 0.0, 0.0 ) };
    for ( Index f = 0; f < 5; ++f )
        store3( h.x, f, start[f] );
    ContactRig rig( h, params( 1e6, skin ) );
    const std::size_t builds0 = rig.solver.stats().builds;
    const Vec3 u = Vec3( 1.0, 2.0, 2.0 ) * ( 1.0 / 3.0 ), pivot( 10.0, -4.0, 7.0 );
    HostState moved = h;
    std::size_t most_flyers = 0;
    for ( int k = 1; k <= 100; ++k )
    {
        for ( Index f = 0; f < 5; ++f )
        {
            // A flyer stops once it overlaps another sphere by 0.05 m (it has landed).
            double gap = 1e300;
            for ( Index j = 0; j < moved.numOwned(); ++j )
                if ( j != f )
                    gap = std::min( gap, norm( load3( moved.x, f ) - load3( moved.x, j ) ) - moved.radius( f ) -
                                             moved.radius( j ) );
            if ( gap < -0.05 )
                step[f] = Vec3();
            store3( moved.x, f, load3( moved.x, f ) + step[f] );
        }
        placeRigidly( rig, moved, rotationMatrix( 0.02 * k * u ), pivot, Vec3( 0.05 * k, 0.0, -0.02 * k ) );
        rig.forces( 0.0 );
        ASSERT_EQ( touchingFound( rig.solver ), touchingBruteForce( rig.host() ) ) << "frame " << k;
        most_flyers = std::max( most_flyers, rig.solver.stats().flyers );
    }
    EXPECT_EQ( norm( step[2] ) + norm( step[3] ) + norm( step[4] ), 0.0 ) << "three flyers must have landed";
    EXPECT_GE( most_flyers, 5u );
    const std::size_t builds = rig.solver.stats().builds - builds0;
    EXPECT_GE( builds, 3u );
    EXPECT_LE( builds, 12u ) << "the two-largest test alone needs ~60";
    std::printf( "list builds over 100 frames: %zu\n", builds );
}

TEST( ContactDetection, GrowingListsNeverDropAContact )
{
    // Start sparse, then squeeze everything into a small box: the lists grow by their counts.
    HostState h = polydisperse( 400, 1.0, 2.0, 200.0, 9 );
    ContactRig rig( h, params( 1e6, 0.2 ) );
    EXPECT_LT( rig.solver.stats().pair_contacts, 20u );
    for ( Index i = 0; i < h.numOwned(); ++i )
        for ( int d = 0; d < 3; ++d )
            h.x( i, d ) *= 0.08;
    ContactRig dense( h, params( 1e6, 0.2 ) );
    EXPECT_EQ( touchingFound( dense.solver ), touchingBruteForce( h ) );
    EXPECT_GT( dense.solver.stats().pair_contacts, 500u );
}

TEST( ContactDetection, AContactThatEndsAtARebuildLeavesNoSpringBehind )
{
    // A sheared pair (0, 1) loads its springs; then sphere 1 is moved off, still within the skin,
    // and the list is rebuilt at that evaluation (the history carried over, the contact then found
    // apart), then moved back: it touches as a new contact, springs from zero, as a solver without
    // that past finds it. Beside it, pairs that stay apart within the skin, so that most slots are
    // apart (the lanes sort the slots and leave the history of slots that were already apart).
    const Index n = 12;
    HostState h = spheres( n, 1.0, 1000.0 );
    h.x( 1, 0 ) = 1.999; // overlap 1 mm
    h.v( 1, 1 ) = 1e-3;
    h.omega( 1, 0 ) = 0.05;
    for ( Index i = 2; i < n; ++i )
    {
        h.x( i, 0 ) = 10.0 * double( i / 2 ) + ( i % 2 == 0 ? 0.0 : 2.05 ); // gap 0.05 m < skin
        h.id( i ) = 100 + i;
    }
    h.id( 0 ) = 40;
    h.id( 1 ) = 10;
    const ContactParams p = params( 1e4, 0.2 );
    ContactRig rig( h, p );
    for ( int s = 0; s < 20; ++s )
        rig.step( 1e-3 );
    ContactHistory loaded;
    ASSERT_TRUE( rig.solver.findPairHistory( 10, 40, loaded ) );
    ASSERT_GT( norm( loaded.delta_s ), 1e-6 );
    const auto moveSphere1 = [&]( double x )
    {
        auto hx = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), rig.p.x );
        hx( 1, 0 ) = x;
        Kokkos::deep_copy( rig.p.x, hx );
    };
    ExecSpace space;
    moveSphere1( 2.05 ); // apart, within the skin
    rig.solver.invalidate();
    zeroForces( space, rig.p );
    rig.solver.addForces( space, rig.p, rig.p.v, rig.p.omega, rig.t, 1e-3 );
    EXPECT_EQ( rig.solver.stats().pair_contacts, 0u );
    moveSphere1( 1.999 ); // back: a new contact (no rebuild: within the skin of the last build)
    const auto builds = rig.solver.stats().builds;
    zeroForces( space, rig.p );
    rig.solver.addForces( space, rig.p, rig.p.v, rig.p.omega, rig.t, 1e-3 );
    EXPECT_EQ( rig.solver.stats().builds, builds );
    ContactSolver<ExecSpace> fresh( p );
    zeroForces( space, rig.p );
    fresh.addForces( space, rig.p, rig.p.v, rig.p.omega, rig.t, 1e-3 );
    ContactHistory again, first;
    ASSERT_TRUE( rig.solver.findPairHistory( 10, 40, again ) );
    ASSERT_TRUE( fresh.findPairHistory( 10, 40, first ) );
    EXPECT_EQ( again.delta_s.x, first.delta_s.x );
    EXPECT_EQ( again.delta_s.y, first.delta_s.y );
    EXPECT_EQ( again.delta_s.z, first.delta_s.z );
    EXPECT_EQ( again.delta_t, first.delta_t );
    EXPECT_LT( norm( again.delta_s ), 0.1 * norm( loaded.delta_s ) ) << "the old spring came back";
}

TEST( ContactDetection, ListsRebuiltEveryStepGiveTheSameTrajectory )
{
    // contact.rebuild_every_steps: when the list is rebuilt does not change the result (each
    // particle sums its contacts by partner id, the history follows by key), so a list rebuilt at
    // every step, every 3 steps and only by displacement give the same bits.
    HostState h = polydisperse( 300, 0.5, 1.0, 12.0, 5 );
    ContactParams p = params( 1e7, 0.1 );
    p.walls = { Wall::plane( Vec3(), Vec3( 0, 0, 1 ) ) };
    std::vector<HostState> ends;
    std::vector<std::size_t> builds;
    for ( long every : { 0L, 1L, 3L } )
    {
        p.rebuild_every_steps = every;
        const RigRun run = runRig( h, p, Vec3( 0, 0, -9.81 ), 400, 2e-4 );
        EXPECT_GT( run.stats.pair_contacts, 50u );
        ends.push_back( run.end );
        builds.push_back( run.stats.builds );
    }
    EXPECT_LT( builds[0], 100u ); // (the falling clump moves through its skin)
    EXPECT_EQ( builds[1], 401u ); // the first evaluation's, then one per step
    EXPECT_GE( builds[2], 134u ); // every 3 steps at least
    for ( std::size_t r = 1; r < ends.size(); ++r )
        expectSameTrajectory( ends[r], ends[0], "run " + std::to_string( r ) );
}

#if defined( KOKKOS_ENABLE_SERIAL )
TEST( ContactDetection, TrajectoriesAreTheSameOnSerialAndThisSpace )
{
    // A dense polydisperse clump collapsing under a uniform field onto a floor, full model.
    HostState h = polydisperse( 300, 0.5, 1.0, 12.0, 5 );
    ContactParams p = params( 1e7, 0.1 );
    p.walls = { Wall::plane( Vec3(), Vec3( 0, 0, 1 ) ) };
    ContactRig here( h, p, Vec3( 0, 0, -9.81 ) );
    ParticleState<Kokkos::HostSpace> hs = h;
    ContactSolver<Kokkos::Serial> serial( p );
    Kokkos::View<double*[3], Kokkos::HostSpace> vp( "vp", h.numOwned() ), wp( "wp", h.numOwned() );
    Kokkos::Serial s;
    double t = 0;
    auto serialForces = [&]( double dt )
    {
        predictVelocities( s, hs, dt, vp, wp );
        zeroForces( s, hs );
        addUniformField( s, hs, Vec3( 0, 0, -9.81 ) );
        serial.addForces( s, hs, vp, wp, t, dt );
    };
    serialForces( 0.0 );
    const double dt = 2e-4;
    for ( int k = 0; k < 500; ++k )
    {
        here.step( dt );
        leapfrogStep( s, hs, dt,
                      [&]
                      {
                          t += dt;
                          serialForces( dt );
                      } );
    }
    const HostState a = here.host();
    EXPECT_GT( here.solver.stats().pair_contacts, 50u );
    for ( Index i = 0; i < h.numOwned(); ++i )
        for ( int d = 0; d < 3; ++d )
        {
            // Host spaces: bitwise (no atomics in the force path, sorted lists). A GPU may fuse
            // multiply-adds: there the trajectories agree to round-off growth.
            if ( std::is_same<MemSpace, Kokkos::HostSpace>::value )
                ASSERT_EQ( a.x( i, d ), hs.x( i, d ) ) << i;
            else
                ASSERT_NEAR( a.x( i, d ), hs.x( i, d ), 1e-9 ) << i;
        }
}
#endif
