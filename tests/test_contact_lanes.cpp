// The contact law in vector lanes (contact/ContactLanes.hpp): its branch-free form (evaluate<true>,
// every case computed and one selected) gives the branching form's bits on every case of the law
// (new, followed and flipped normals; turned or not about n; sticking, slipping and capped
// sliders; the "normal" spring frame), and says where it does not apply (a turn that needs libm's
// trigonometry); so does the lanes' lean form (evaluate<true, true>: in the "pair" frame, the turn of
// a followed normal only), which must say that a new contact or a flipped normal is not its case.
// Compiled for this machine's CPU where RUBBLE_NATIVE is on, as the kernels are.
#include "ContactRig.hpp"

#include "contact/ContactLanes.hpp"
#include "core/Random.hpp"

#include <gtest/gtest.h>

#include <cstring>

using namespace rubble;
using namespace rubble::test;

namespace
{
bool sameBits( const Vec3& a, const Vec3& b ) { return std::memcmp( &a, &b, sizeof( Vec3 ) ) == 0; }

Vec3 unit( Random& rng )
{
    const Vec3 v( rng.uniform( -1, 1 ), rng.uniform( -1, 1 ), rng.uniform( -1, 1 ) );
    return ( 1.0 / norm( v ) ) * v;
}

// Contact k of a set that visits every case of the law in turn.
void caseOf( int k, Random& rng, ContactPoint& c, ContactHistory& h, double& dt )
{
    const double ri = rng.uniform( 0.5, 1.0 ), rj = rng.uniform( 0.5, 1.0 );
    const Vec3 n = unit( rng );
    const double x = rng.uniform( 1e-5, 1e-2 ) * ( ri + rj );
    const Vec3 xi( 0, 0, 0 ), xj = ( ri + rj - x ) * n;
    const double v = ( k % 5 == 0 ) ? 10.0 : 1e-2; // fast sliding: slips and caps
    const Vec3 vi = v * unit( rng ), vj = v * unit( rng );
    const double w = ( k % 7 == 0 ) ? 30.0 : 0.1; // fast spins: the rolling and twisting caps
    const Vec3 wi = w * unit( rng ), wj = w * unit( rng );
    c = pairContact( xi, xj, ri, rj, 1.0, 2.0, vi, vj, wi, wj );
    dt = 1e-4;
    h = ContactHistory();
    switch ( k % 6 )
    {
    case 0: // a new contact: no springs, no previous normal
        break;
    case 1: // a flipped normal: projection at length
        h.normal_prev = -1.0 * n;
        h.delta_s = 1e-3 * unit( rng );
        h.delta_r = 1e-2 * unit( rng );
        break;
    case 2: // no turn about n (phi = 0)
        c.spin_n = 0.0;
        h.normal_prev = n;
        h.delta_s = 1e-4 * cross( n, unit( rng ) );
        break;
    default: // followed normal, springs of every size (k_S |delta| above and below the limit)
        h.normal_prev = unit( rng ) + Vec3( 20 * n.x, 20 * n.y, 20 * n.z );
        h.normal_prev = ( 1.0 / norm( h.normal_prev ) ) * h.normal_prev;
        h.delta_s = rng.uniform( 0.0, 1.0 ) * ( k % 4 == 0 ? 1.0 : 1e-4 ) * cross( n, unit( rng ) );
        h.delta_r = rng.uniform( 0.0, 1.0 ) * ( k % 3 == 0 ? 1.0 : 1e-3 ) * cross( n, unit( rng ) );
        h.delta_t = rng.uniform( -1.0, 1.0 ) * ( k % 8 == 0 ? 1.0 : 1e-4 );
        break;
    }
    if ( k % 11 == 0 )
        c.spin_n = 500.0; // phi = 0.05 rad: cos and sin from libm
}
} // namespace

TEST( ContactLanes, BranchFreeLawGivesTheBranchingLawsBits )
{
    for ( bool pair_frame : { true, false } )
    {
        ContactMaterial mat;
        mat.k_n = 1e3;
        mat.spring_frame_pair = pair_frame;
        const SpringDashpotSlider model( mat );
        Random rng( 11 );
        int exact = 0, libm = 0, slipped = 0, lean = 0, not_lean = 0;
        for ( int k = 0; k < 4000; ++k )
        {
            ContactPoint c;
            ContactHistory h0;
            double dt;
            caseOf( k, rng, c, h0, dt );
            ContactHistory ha = h0, hb = h0;
            const ContactResult a = model.evaluate( c, dt, ha );
            const ContactResult b = model.evaluate<true>( c, dt, hb );
            if ( pair_frame && model.eagerIsExact( c, dt ) )
            {
                ContactHistory hl = h0;
                const ContactResult l = model.evaluate<true, true>( c, dt, hl );
                if ( model.eagerIsExact<true>( c, dt, h0 ) )
                {
                    ++lean;
                    ASSERT_TRUE( sameBits( a.force_i, l.force_i ) && sameBits( a.torque_i, l.torque_i ) &&
                                 sameBits( a.torque_j, l.torque_j ) && sameBits( ha.delta_s, hl.delta_s ) &&
                                 sameBits( ha.delta_r, hl.delta_r ) )
                        << "lean lanes, contact " << k;
                }
                else
                {
                    ++not_lean;
                    ASSERT_LT( k % 6, 2 ) << "only new contacts and flipped normals leave the lean form, " << k;
                }
            }
            if ( !model.eagerIsExact( c, dt ) )
            {
                ++libm;
                ASSERT_EQ( k % 11, 0 ) << k;
                continue;
            }
            ++exact;
            slipped += norm( ha.delta_s ) < norm( h0.delta_s ) * 0.999;
            ASSERT_TRUE( sameBits( a.force_i, b.force_i ) ) << "contact " << k;
            ASSERT_TRUE( sameBits( a.torque_i, b.torque_i ) ) << "contact " << k;
            ASSERT_TRUE( sameBits( a.torque_j, b.torque_j ) ) << "contact " << k;
            ASSERT_TRUE( sameBits( ha.delta_s, hb.delta_s ) ) << "contact " << k;
            ASSERT_TRUE( sameBits( ha.delta_r, hb.delta_r ) ) << "contact " << k;
            ASSERT_TRUE( sameBits( ha.normal_prev, hb.normal_prev ) ) << "contact " << k;
            ASSERT_EQ( std::memcmp( &ha.delta_t, &hb.delta_t, sizeof( double ) ), 0 ) << "contact " << k;
        }
        EXPECT_GT( libm, 300 ); // (every 11th, in the "normal" frame too: the lanes still check it)
        EXPECT_GT( exact, 3000 );
        EXPECT_GT( slipped, 100 ); // the sliders' cut was visited
        if ( pair_frame )
        {
            EXPECT_GT( lean, 2000 );
            EXPECT_GT( not_lean, 1000 ); // (a third of the cases: new and flipped)
        }
    }
}

TEST( ContactLanes, LanesGiveTheOneByOneKernelsTrajectory )
{
    // A dense polydisperse clump falling onto a floor (pairs, walls, slips, new and ended contacts),
    // 400 steps with the pair and wall contacts in lanes, one by one, and in lanes with the histories
    // prefetched (SlotPrefetch.hpp, on whatever the list's length): the same bits. (Where the
    // build has no lanes, both runs are one by one.) With spins large enough that some turns need
    // libm. Twice: with a wide skin, where fewer than half of the slots touch (the lanes sort each
    // owner's slots into apart and near first), and with a thin one, where most do (no sort).
    HostState h = polydisperse( 300, 0.5, 1.0, 12.0, 5 );
    Random rng( 5 );
    for ( Index i = 0; i < h.numOwned(); ++i )
        for ( int d = 0; d < 3; ++d )
            h.omega( i, d ) = rng.uniform( -80.0, 80.0 ); // |phi| up to ~1e-2 rad per step
    ContactParams p;
    p.material.k_n = 1e7;
    // A floor and three sides through the clump's edges (enough wall contacts for full batches).
    p.walls = { Wall::plane( Vec3(), Vec3( 0, 0, 1 ) ), Wall::plane( Vec3(), Vec3( 1, 0, 0 ) ),
                Wall::plane( Vec3(), Vec3( 0, 1, 0 ) ), Wall::plane( Vec3( 12, 0, 0 ), Vec3( -1, 0, 0 ) ) };
    for ( const double skin : { 0.3, 0.002 } )
    {
        p.skin = skin;
        std::vector<HostState> ends;
        for ( int run_kind = 0; run_kind < 3; ++run_kind ) // lanes, one by one, lanes with prefetch
        {
            p.lanes = run_kind != 1;
            p.prefetch_any_size = run_kind == 2;
            const RigRun run = runRig( h, p, Vec3( 0, 0, -9.81 ), 400, 2e-4 );
            EXPECT_GT( run.stats.pair_contacts, 50u );
            EXPECT_GT( run.stats.wall_contacts, 20u );
            const double touching = double( run.stats.pair_contacts ) / double( run.stats.candidate_pairs );
            if ( skin > 0.1 )
                EXPECT_LT( touching, 0.5 ) << "the wide skin should leave most slots apart";
            else
                EXPECT_GT( touching, 0.5 ) << "the thin skin should leave most slots touching";
            ends.push_back( run.end );
        }
        expectSameTrajectory( ends[0], ends[1], "lanes vs one by one, skin " + std::to_string( skin ) );
        expectSameTrajectory( ends[0], ends[2], "lanes vs lanes prefetching, skin " + std::to_string( skin ) );
    }
}
