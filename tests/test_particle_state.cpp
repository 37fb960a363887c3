// ParticleState: resize keeps data, permute and sort keep every field of a particle together.
#include "TestSpace.hpp"

#include "core/ParticleState.hpp"
#include "core/Random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>

using namespace rubble;
using State = ParticleState<test::MemSpace>;

namespace
{
// Fills every field of particle i from its id, so any mix-up between fields is visible.
void fillFromId( HostState& h )
{
    for ( Index i = 0; i < h.numOwned(); ++i )
    {
        const double k = static_cast<double>( h.id( i ) );
        for ( int d = 0; d < 3; ++d )
        {
            h.x( i, d ) = k + 0.1 * d;
            h.v( i, d ) = 2 * k + 0.1 * d;
            h.omega( i, d ) = 3 * k + 0.1 * d;
            h.force( i, d ) = 4 * k + 0.1 * d;
            h.torque( i, d ) = 5 * k + 0.1 * d;
        }
        h.radius( i ) = 6 * k;
        h.mass( i ) = 7 * k;
        h.inertia( i ) = 8 * k;
        h.group( i ) = static_cast<int>( h.id( i ) % 5 );
    }
}

void expectConsistent( const HostState& h )
{
    std::size_t fields = 0;
    h.forEachField( [&]( const char*, auto& ) { ++fields; } );
    EXPECT_EQ( fields, 10u ) << "a field was added: extend fillFromId and this check";
    for ( Index i = 0; i < h.numOwned(); ++i )
    {
        const double k = static_cast<double>( h.id( i ) );
        for ( int d = 0; d < 3; ++d )
        {
            ASSERT_EQ( h.x( i, d ), k + 0.1 * d );
            ASSERT_EQ( h.v( i, d ), 2 * k + 0.1 * d );
            ASSERT_EQ( h.omega( i, d ), 3 * k + 0.1 * d );
            ASSERT_EQ( h.force( i, d ), 4 * k + 0.1 * d );
            ASSERT_EQ( h.torque( i, d ), 5 * k + 0.1 * d );
        }
        ASSERT_EQ( h.radius( i ), 6 * k );
        ASSERT_EQ( h.mass( i ), 7 * k );
        ASSERT_EQ( h.inertia( i ), 8 * k );
        ASSERT_EQ( h.group( i ), static_cast<int>( h.id( i ) % 5 ) );
    }
}
// ~id for each particle (a device kernel outside TEST bodies: nvcc forbids extended lambdas in
// private member functions such as TestBody).
Kokkos::View<std::uint64_t*, test::MemSpace> reversedIds( const State& s )
{
    Kokkos::View<std::uint64_t*, test::MemSpace> keys( "keys", s.numOwned() );
    auto ids = s.id;
    Kokkos::parallel_for(
        "reversedIds", Kokkos::RangePolicy<test::ExecSpace>( 0, s.numOwned() ),
        KOKKOS_LAMBDA( const Index i ) { keys( i ) = ~ids( i ); } );
    return keys;
}
} // namespace

TEST( ParticleState, ResizeKeepsOwnedDataAndMakesRoomForGhosts )
{
    HostState h( 100 );
    for ( Index i = 0; i < 100; ++i )
        h.id( i ) = 1000 + i;
    fillFromId( h );
    State s = copyState<test::MemSpace>( h );
    s.resize( 100, 50 );
    EXPECT_EQ( s.numOwned(), 100u );
    EXPECT_EQ( s.numGhost(), 50u );
    EXPECT_GE( s.capacity(), 150u );
    s.resize( 5000 ); // grows
    EXPECT_EQ( s.size(), 5000u );
    s.resize( 100 );
    expectConsistent( copyState<Kokkos::HostSpace>( s ) );
}

TEST( ParticleState, PermuteKeepsEveryFieldTogether )
{
    const Index n = 1000;
    HostState h( n );
    for ( Index i = 0; i < n; ++i )
        h.id( i ) = 3 * i + 11;
    fillFromId( h );
    std::vector<Index> perm( n );
    std::iota( perm.begin(), perm.end(), 0 );
    Random rng( 5 );
    for ( Index i = n - 1; i > 0; --i )
        std::swap( perm[i], perm[rng.next() % ( i + 1 )] );
    State s = copyState<test::MemSpace>( h );
    Kokkos::View<Index*, test::MemSpace> p( "perm", n );
    auto ph = Kokkos::create_mirror_view( p );
    for ( Index i = 0; i < n; ++i )
        ph( i ) = perm[i];
    Kokkos::deep_copy( p, ph );
    s.permute( test::ExecSpace(), p );
    const HostState out = copyState<Kokkos::HostSpace>( s );
    for ( Index i = 0; i < n; ++i )
        ASSERT_EQ( out.id( i ), h.id( perm[i] ) );
    expectConsistent( out );
    Kokkos::View<Index*, test::MemSpace> wrong( "wrong", n - 1 );
    EXPECT_THROW( s.permute( test::ExecSpace(), wrong ), std::invalid_argument );
}

TEST( ParticleState, SortByKeyAndBackById )
{
    const Index n = 3000;
    HostState h( n );
    Random rng( 6 );
    std::set<std::uint64_t> used;
    for ( Index i = 0; i < n; ++i )
    {
        std::uint64_t id;
        do
            id = rng.next() >> 20;
        while ( !used.insert( id ).second );
        h.id( i ) = id;
    }
    fillFromId( h );
    State s = copyState<test::MemSpace>( h );
    // Sort by a key unrelated to the id (the reversed id bits): keys are unique.
    auto keys = reversedIds( s );
    s.sortByKey( test::ExecSpace(), keys );
    HostState sorted = copyState<Kokkos::HostSpace>( s );
    for ( Index i = 1; i < n; ++i )
        ASSERT_GT( sorted.id( i - 1 ), sorted.id( i ) ); // ascending ~id = descending id
    expectConsistent( sorted );
    s.sortById( test::ExecSpace() );
    HostState back = copyState<Kokkos::HostSpace>( s );
    for ( Index i = 1; i < n; ++i )
        ASSERT_LT( back.id( i - 1 ), back.id( i ) );
    expectConsistent( back );
}
