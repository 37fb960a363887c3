// The halo exchange on real MPI ranks (core/app/run/RankHalo: exchangeHalo; issue 17 item 2): every
// rank holds only its own particles of a cloud, exchanges halos, and then has every contact
// candidate of its particles within the skin (checked against the whole cloud, which each rank
// can regenerate), with the other ranks' rows bit for bit. Own main: MPI is initialised here.
// ctest: plain (one rank: no ghosts) and under mpirun -np 2 and 3.
#include "core/Comm.hpp"
#include "core/app/run/RankHalo.hpp"
#include "core/app/run/RankPartition.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

using namespace rubble;

TEST( RankHaloMpi, EveryRankGetsTheContactCandidatesOfItsParticles )
{
    const Comm& comm = Comm::world();
    // The same polydisperse lattice on every rank (grains r 0.9-1 at spacing 2, one in 97 a boulder).
    const std::size_t n = 4000;
    std::mt19937_64 rng( 5 );
    std::uniform_real_distribution<double> u( 0, 1 );
    const auto side = static_cast<std::size_t>( std::ceil( std::cbrt( double( n ) ) ) );
    std::vector<double> x, radius;
    std::vector<std::uint64_t> ids;
    for ( std::size_t i = 0; i < n; ++i )
    {
        const std::size_t c[3] = { i % side, ( i / side ) % side, i / ( side * side ) };
        for ( int d = 0; d < 3; ++d )
            x.push_back( 2.0 * c[d] + 0.3 * ( u( rng ) - 0.5 ) );
        radius.push_back( i % 97 == 0 ? 2 + u( rng ) : 0.9 + 0.1 * u( rng ) );
        ids.push_back( 100 + 3 * i );
    }
    const RankPartition part( comm.size(), x, ids, std::vector<double>( n, 1.0 ) );
    const auto& owned = part.particlesByRank()[comm.rank()];
    // This rank's rows: x, y, z, radius, id (and nothing of the other ranks' particles).
    constexpr int width = 5;
    std::vector<double> rows;
    for ( const Index i : owned )
        rows.insert( rows.end(), { x[3 * i], x[3 * i + 1], x[3 * i + 2], radius[i], double( ids[i] ) } );
    const double skin = 0.3;
    const std::vector<double> ghosts = exchangeHalo( comm, rows, width, skin );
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

int main( int argc, char* argv[] )
{
    Comm::initialise( &argc, &argv );
    ::testing::InitGoogleTest( &argc, argv );
    const int failed = RUN_ALL_TESTS();
    Comm::finalise();
    return failed;
}
