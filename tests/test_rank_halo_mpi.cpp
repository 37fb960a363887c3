// The halo exchange on real MPI ranks (core/app/run/RankHalo: HaloExchange; issue 17 item 2): every
// rank holds only its own particles of a cloud, exchanges halos, and then has every contact
// candidate of its particles within the skin (checked against the whole cloud, which each rank
// can regenerate), with the other ranks' rows bit for bit. Own main: MPI is initialised here.
// ctest: plain (one rank: no ghosts) and under mpirun -np 2 and 3.
#include "core/Comm.hpp"
#include "core/app/run/RankHalo.hpp"
#include "core/app/run/RankMigration.hpp"
#include "core/app/run/RankPartition.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

using namespace rubble;

namespace
{
// The same polydisperse lattice on every rank (grains r 0.9-1 at spacing 2, one in 97 a boulder).
struct Cloud
{
    std::size_t n = 4000;
    std::vector<double> x, radius;
    std::vector<std::uint64_t> ids;
    Cloud()
    {
        std::mt19937_64 rng( 5 );
        std::uniform_real_distribution<double> u( 0, 1 );
        const auto side = static_cast<std::size_t>( std::ceil( std::cbrt( double( n ) ) ) );
        for ( std::size_t i = 0; i < n; ++i )
        {
            const std::size_t c[3] = { i % side, ( i / side ) % side, i / ( side * side ) };
            for ( int d = 0; d < 3; ++d )
                x.push_back( 2.0 * c[d] + 0.3 * ( u( rng ) - 0.5 ) );
            radius.push_back( i % 97 == 0 ? 2 + u( rng ) : 0.9 + 0.1 * u( rng ) );
            ids.push_back( 100 + 3 * i );
        }
    }
    double distance2( std::size_t i, std::size_t j ) const
    {
        double d2 = 0;
        for ( int d = 0; d < 3; ++d )
            d2 += ( x[3 * i + d] - x[3 * j + d] ) * ( x[3 * i + d] - x[3 * j + d] );
        return d2;
    }
    std::vector<double> row( std::size_t i ) const
    {
        return { x[3 * i], x[3 * i + 1], x[3 * i + 2], radius[i], double( ids[i] ) };
    }
};
} // namespace

TEST( RankHaloMpi, EveryRankGetsTheContactCandidatesOfItsParticles )
{
    const Comm& comm = Comm::world();
    const Cloud cloud;
    const std::size_t n = cloud.n;
    const std::vector<double>&x = cloud.x, &radius = cloud.radius;
    const std::vector<std::uint64_t>& ids = cloud.ids;
    const RankPartition part( comm.size(), x, ids, std::vector<double>( n, 1.0 ) );
    const auto& owned = part.particlesByRank()[comm.rank()];
    // This rank's rows: x, y, z, radius, id (and nothing of the other ranks' particles).
    constexpr int width = 5;
    std::vector<double> rows;
    for ( const Index i : owned )
        rows.insert( rows.end(), { x[3 * i], x[3 * i + 1], x[3 * i + 2], radius[i], double( ids[i] ) } );
    const double skin = 0.3;
    const std::vector<double> ghosts = HaloExchange().plan( comm, rows, width, skin );
    ASSERT_EQ( ghosts.size() % width, 0u );
    std::map<std::uint64_t, const double*> ghost_of;
    for ( std::size_t k = 0; k < ghosts.size(); k += width )
        ghost_of[static_cast<std::uint64_t>( ghosts[k + 4] )] = &ghosts[k];
    EXPECT_EQ( ghost_of.size() * width, ghosts.size() ) << "a particle received twice";
    std::size_t needed = 0;
    for ( std::size_t j = 0; j < n; ++j )
    {
        const bool mine = part.owner( j ) == comm.rank();
        const auto g = ghost_of.find( ids[j] );
        if ( mine )
        {
            EXPECT_EQ( g, ghost_of.end() ) << "own particle " << ids[j] << " received as a ghost";
            continue;
        }
        if ( g != ghost_of.end() ) // the other rank's row, bit for bit
        {
            for ( int d = 0; d < 3; ++d )
                EXPECT_EQ( g->second[d], x[3 * j + d] );
        }
        bool candidate = false;
        for ( const Index i : owned )
        {
            double d2 = 0;
            for ( int d = 0; d < 3; ++d )
                d2 += ( x[3 * i + d] - x[3 * j + d] ) * ( x[3 * i + d] - x[3 * j + d] );
            const double reach = radius[i] + radius[j] + skin;
            candidate = candidate || d2 <= reach * reach;
        }
        needed += candidate;
        EXPECT_TRUE( !candidate || g != ghost_of.end() )
            << "rank " << comm.rank() << " of " << comm.size() << " lacks particle " << ids[j];
    }
    if ( comm.size() == 1 )
        EXPECT_TRUE( ghosts.empty() );
    else
        EXPECT_GT( needed, 0u ); // the cut has particles across it
    std::printf( "rank %d of %d: %zu owned, %zu ghosts, %zu of them needed\n", comm.rank(), comm.size(), owned.size(),
                 ghost_of.size(), needed );
}

TEST( RankHaloMpi, ARefreshSendsTheSameParticlesCurrentRows )
{
    // Between rebuilds the ghosts are the same particles with new positions: after every particle
    // moved (the same displacement field on every rank), refresh() gives their moved rows, in the
    // planned order, without planning again.
    const Comm& comm = Comm::world();
    Cloud c;
    const RankPartition part( comm.size(), c.x, c.ids, std::vector<double>( c.n, 1.0 ) );
    const auto& owned = part.particlesByRank()[comm.rank()];
    auto rowsOf = [&]()
    {
        std::vector<double> rows;
        for ( const Index i : owned )
        {
            const auto r = c.row( i );
            rows.insert( rows.end(), r.begin(), r.end() );
        }
        return rows;
    };
    HaloExchange halo;
    const std::vector<double> before = halo.plan( comm, rowsOf(), 5, 0.3 );
    for ( std::size_t i = 0; i < c.n; ++i )
        for ( int d = 0; d < 3; ++d )
            c.x[3 * i + d] += 0.05 * std::sin( 0.37 * double( i ) + d );
    const std::vector<double> after = halo.refresh( comm, rowsOf() );
    ASSERT_EQ( after.size(), before.size() );
    std::map<std::uint64_t, std::size_t> index_of;
    for ( std::size_t i = 0; i < c.n; ++i )
        index_of[c.ids[i]] = i;
    for ( std::size_t k = 0; k < after.size(); k += 5 )
    {
        ASSERT_EQ( after[k + 4], before[k + 4] ); // the same particle in the same place
        const std::size_t i = index_of.at( static_cast<std::uint64_t>( after[k + 4] ) );
        for ( int d = 0; d < 3; ++d )
            EXPECT_EQ( after[k + d], c.x[3 * i + d] );
    }
}

TEST( RankHaloMpi, MigrationTakesEachSpringToBothOfItsParticles )
{
    // Partition A (equal counts), then B (the costs weighted along z, the first axis of the Morton cut: other cuts);
    // the contacts are the pairs within r_i + r_j + 0.3, each with a spring row (id_i, id_j with i < j, three
    // spring values of the pair), held by the ranks of both particles, as in a domain-decomposed run. After the
    // migration every rank holds B's particles and the springs of B's particles, bit for bit, each once.
    const Comm& comm = Comm::world();
    const Cloud c;
    const RankPartition a( comm.size(), c.x, c.ids, std::vector<double>( c.n, 1.0 ) );
    std::vector<double> weight( c.n );
    for ( std::size_t i = 0; i < c.n; ++i )
        weight[i] = 1.0 + c.x[3 * i + 2] * c.x[3 * i + 2] / 100.0;
    const RankPartition b( comm.size(), c.x, c.ids, weight );
    std::vector<std::vector<double>> springs; // every contact's row, in (id_i, id_j) order
    std::vector<std::pair<std::size_t, std::size_t>> members;
    for ( std::size_t i = 0; i < c.n; ++i )
        for ( std::size_t j = i + 1; j < c.n; ++j )
        {
            const double reach = c.radius[i] + c.radius[j] + 0.3;
            if ( c.distance2( i, j ) > reach * reach )
                continue;
            springs.push_back( { double( c.ids[i] ), double( c.ids[j] ), std::sin( 0.1 * c.ids[i] + 0.01 * c.ids[j] ),
                                 std::cos( 0.3 * c.ids[j] ), 1e-3 * double( c.ids[i] % 17 ) } );
            members.emplace_back( i, j );
        }
    auto mine = [&]( const RankPartition& part, std::vector<double>& rows, std::vector<double>& history )
    {
        for ( std::size_t i = 0; i < c.n; ++i ) // ascending index = ascending id
            if ( part.owner( i ) == comm.rank() )
            {
                const auto r = c.row( i );
                rows.insert( rows.end(), r.begin(), r.end() );
            }
        for ( std::size_t k = 0; k < springs.size(); ++k )
            if ( part.owner( members[k].first ) == comm.rank() || part.owner( members[k].second ) == comm.rank() )
                history.insert( history.end(), springs[k].begin(), springs[k].end() );
    };
    std::vector<double> rows_a, history_a, rows_b, history_b;
    mine( a, rows_a, history_a );
    mine( b, rows_b, history_b );
    std::vector<int> to;
    for ( std::size_t i = 0; i < c.n; ++i )
        if ( a.owner( i ) == comm.rank() )
            to.push_back( b.owner( i ) );
    std::map<double, int> rank_under_b;
    for ( std::size_t i = 0; i < c.n; ++i )
        rank_under_b[double( c.ids[i] )] = b.owner( i );
    const std::vector<double> particles = migrateParticles( comm, rows_a, 5, 4, to );
    const std::vector<double> history =
        routeSprings( comm, history_a, 5, 2, { 0, 1 }, [&]( double id ) { return rank_under_b.at( id ); } );
    EXPECT_EQ( particles, rows_b ) << "rank " << comm.rank() << ": not B's particles";
    EXPECT_EQ( history, history_b ) << "rank " << comm.rank() << ": not the springs of B's particles";
    if ( comm.size() > 1 )
    {
        EXPECT_NE( rows_a, rows_b );       // the partition did move particles
        EXPECT_NE( history_a, history_b ); // and springs
    }
    std::printf( "rank %d of %d: %zu -> %zu particles, %zu -> %zu springs (of %zu)\n", comm.rank(), comm.size(),
                 rows_a.size() / 5, particles.size() / 5, history_a.size() / 5, history.size() / 5, springs.size() );
}

int main( int argc, char* argv[] )
{
    Comm::initialise( &argc, &argv );
    ::testing::InitGoogleTest( &argc, argv );
    const int failed = RUN_ALL_TESTS();
    Comm::finalise();
    return failed;
}
