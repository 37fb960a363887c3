// The halo of a rank (core/app/run/RankHalo; issue 17 item 2): the particles another rank sends must
// include every contact candidate of the receiving rank's own particles within the neighbour skin
// (checked against all pairs), and not much more.
#include "core/app/run/RankHalo.hpp"
#include "core/app/run/RankPartition.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>

using namespace rubble;

namespace
{
struct Cloud
{
    std::vector<double> x, radius;
    std::vector<std::uint64_t> ids;
};

// A packing-like polydisperse cloud: grains (r 0.9-1) on a jittered cubic lattice of spacing 2 (as
// dense as a pile's contacts), one in 97 a boulder (r 2-3) that overlaps its neighbours.
Cloud polydisperseCloud( std::size_t n, unsigned seed )
{
    std::mt19937_64 rng( seed );
    std::uniform_real_distribution<double> u( 0, 1 );
    const auto side = static_cast<std::size_t>( std::ceil( std::cbrt( double( n ) ) ) );
    Cloud c;
    for ( std::size_t i = 0; i < n; ++i )
    {
        const std::size_t cell[3] = { i % side, ( i / side ) % side, i / ( side * side ) };
        for ( int d = 0; d < 3; ++d )
            c.x.push_back( 2.0 * cell[d] + 0.3 * ( u( rng ) - 0.5 ) );
        c.radius.push_back( i % 97 == 0 ? 2 + u( rng ) : 0.9 + 0.1 * u( rng ) );
        c.ids.push_back( 1000 + 7 * i );
    }
    return c;
}
} // namespace

TEST( RankHalo, EveryContactCandidateOfARanksParticlesIsSentToIt )
{
    const Cloud c = polydisperseCloud( 3000, 17 );
    const std::size_t n = c.radius.size();
    const double skin = 0.3;
    std::size_t total_sent = 0, total_needed = 0;
    for ( int ranks : { 1, 2, 3, 5 } )
    {
        const RankPartition part( ranks, c.x, c.ids, std::vector<double>( n, 1.0 ) );
        const auto& owned = part.particlesByRank();
        std::vector<std::vector<HaloBox>> boxes( ranks );
        for ( int r = 0; r < ranks; ++r )
            boxes[r] = rankRegionBoxes( owned[r], c.x.data(), c.radius.data() );
        for ( int me = 0; me < ranks; ++me )
        {
            const auto sends = haloSendLists( me, boxes, owned[me], c.x.data(), c.radius.data(), skin );
            ASSERT_EQ( sends.size(), std::size_t( ranks ) );
            EXPECT_TRUE( sends[me].empty() );
            for ( int r = 0; r < ranks; ++r )
            {
                if ( r == me )
                    continue;
                EXPECT_TRUE( std::is_sorted( sends[r].begin(), sends[r].end() ) );
                const std::set<Index> sent( sends[r].begin(), sends[r].end() );
                // Every particle j of mine within r_i + r_j + skin of a particle i of rank r.
                std::set<Index> needed;
                for ( const Index j : owned[me] )
                    for ( const Index i : owned[r] )
                    {
                        double d2 = 0;
                        for ( int d = 0; d < 3; ++d )
                            d2 += ( c.x[3 * i + d] - c.x[3 * j + d] ) * ( c.x[3 * i + d] - c.x[3 * j + d] );
                        const double reach = c.radius[i] + c.radius[j] + skin;
                        if ( d2 <= reach * reach )
                        {
                            needed.insert( j );
                            break;
                        }
                    }
                for ( const Index j : needed )
                    EXPECT_TRUE( sent.count( j ) ) << "rank " << me << " does not send particle " << j << " (r "
                                                   << c.radius[j] << ") to rank " << r << " of " << ranks;
                // A superset, but not every particle.
                total_sent += sent.size();
                total_needed += needed.size();
                EXPECT_LT( sent.size(), owned[me].size() ) << ranks << " ranks, " << me << " -> " << r;
            }
        }
    }
    // The boxes' slack, bounded: measured 2.1 (4 per box) to 2.7 (32 per box) on this cloud, 2.57 at
    // the default 16.
    const double ratio = double( total_sent ) / double( total_needed );
    std::printf( "sent / needed over every pair of ranks: %.2f\n", ratio );
    EXPECT_LT( ratio, 3.0 );
}

TEST( RankHalo, BoxesHoldTheirParticlesAndTheirLargestRadius )
{
    const Cloud c = polydisperseCloud( 500, 3 );
    std::vector<Index> mine;
    for ( Index i = 0; i < c.radius.size(); i += 2 )
        mine.push_back( i );
    const auto boxes = rankRegionBoxes( mine, c.x.data(), c.radius.data(), 32 );
    EXPECT_GE( boxes.size(), ( mine.size() + 31 ) / 32 ); // (more where the Morton order jumps)
    for ( const Index i : mine )
    {
        bool inside = false;
        for ( const auto& b : boxes )
        {
            bool in = c.radius[i] <= b.r_max;
            for ( int d = 0; d < 3; ++d )
                in = in && b.lo[d] <= c.x[3 * i + d] && c.x[3 * i + d] <= b.hi[d];
            inside = inside || in;
        }
        EXPECT_TRUE( inside ) << i;
    }
    EXPECT_TRUE( rankRegionBoxes( {}, c.x.data(), c.radius.data() ).empty() );
}

// Two clusters far apart in one rank's share: 16 consecutive particles in Morton order would make
// one box from the end of one and the start of the other, and that box would bring everything
// between them into the halo. A box is cut where the order jumps (its side stays within 8 of its
// largest radii; fails without the cut: one box spans the gap).
TEST( RankHalo, ABoxDoesNotSpanAJumpOfTheMortonOrder )
{
    std::vector<double> x, radius;
    for ( int cluster = 0; cluster < 2; ++cluster )
        for ( int k = 0; k < 10; ++k )
        {
            x.insert( x.end(), { 100.0 * cluster + 0.5 * ( k % 3 ), 0.5 * ( ( k / 3 ) % 3 ), 0.5 * ( k / 9 ) } );
            radius.push_back( 0.25 );
        }
    std::vector<Index> mine( radius.size() );
    for ( Index i = 0; i < mine.size(); ++i )
        mine[i] = i;
    const auto boxes = rankRegionBoxes( mine, x.data(), radius.data(), 16 );
    ASSERT_GE( boxes.size(), 2u );
    for ( const auto& b : boxes )
        for ( int d = 0; d < 3; ++d )
            EXPECT_LE( b.hi[d] - b.lo[d], 8.0 * b.r_max ) << "axis " << d;
}
