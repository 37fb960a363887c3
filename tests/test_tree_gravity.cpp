// The octree against direct summation and against laws: accuracy at theta = 0.5 and its fall with
// theta, a uniform ball's interior and exterior field, momentum and potential energy, and
// agreement between execution spaces.
#include "TestSpace.hpp"

#include "core/Morton.hpp"
#include "core/Random.hpp"
#include "core/Units.hpp"
#include "kernels/Reductions.hpp"
#include "tree/DirectGravity.hpp"
#include "tree/TreeGravity.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace rubble;
using State = ParticleState<test::MemSpace>;
using AccView = Kokkos::View<double* [3], test::MemSpace>;
using PhiView = Kokkos::View<double*, test::MemSpace>;

namespace
{
HostState ball( Index n, double big_r, double r, double total_mass, std::uint64_t seed, bool clumpy = false )
{
    Random rng( seed );
    HostState h( n );
    for ( Index i = 0; i < n; )
    {
        double x = rng.uniform( -1, 1 ), y = rng.uniform( -1, 1 ), z = rng.uniform( -1, 1 );
        if ( x * x + y * y + z * z > 1 )
            continue;
        if ( clumpy && i % 3 == 0 ) // a dense clump off centre: cells with off-centre mass
        {
            x = 0.6 + 0.05 * x;
            y = 0.1 * y;
            z = 0.05 * z;
        }
        h.x( i, 0 ) = big_r * x;
        h.x( i, 1 ) = big_r * y;
        h.x( i, 2 ) = big_r * z;
        h.radius( i ) = r;
        h.mass( i ) = total_mass / double( n ) * ( 0.5 + rng.uniform() );
        h.inertia( i ) = 0.4 * h.mass( i ) * r * r;
        h.id( i ) = i;
        ++i;
    }
    return h;
}

struct Errors
{
    double rms = 0, p99 = 0, max = 0;
};

// Relative acceleration errors of the tree against direct summation.
Errors treeErrors( const HostState& h, double theta, double* pe_tree = nullptr, double* pe_direct = nullptr )
{
    State s = copyState<test::MemSpace>( h );
    const Index n = h.numOwned();
    AccView a_d( "a_d", n ), a_t( "a_t", n );
    PhiView p_d( "p_d", n ), p_t( "p_t", n );
    directGravity( test::ExecSpace(), s, a_d, p_d );
    TreeGravity<test::ExecSpace> tree( TreeParams{ theta, 16 } );
    tree.compute( test::ExecSpace(), s, a_t, p_t );
    if ( pe_tree )
        *pe_tree = potentialEnergy( test::ExecSpace(), s, p_t );
    if ( pe_direct )
        *pe_direct = potentialEnergy( test::ExecSpace(), s, p_d );
    auto d = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), a_d );
    auto t = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), a_t );
    std::vector<double> rel( n );
    Errors e;
    for ( Index i = 0; i < n; ++i )
    {
        const Vec3 ad = load3( d, i ), at = load3( t, i );
        rel[i] = norm( at - ad ) / norm( ad );
        e.rms += rel[i] * rel[i];
    }
    e.rms = std::sqrt( e.rms / double( n ) );
    std::sort( rel.begin(), rel.end() );
    e.p99 = rel[static_cast<std::size_t>( 0.99 * double( n - 1 ) )];
    e.max = rel.back();
    return e;
}
} // namespace

TEST( Morton, CodesInterleaveAndInvert )
{
    EXPECT_EQ( mortonCode( 1, 0, 0 ), 1u );
    EXPECT_EQ( mortonCode( 0, 1, 0 ), 2u );
    EXPECT_EQ( mortonCode( 0, 0, 1 ), 4u );
    EXPECT_EQ( mortonCode( 3, 0, 0 ), 9u );
    const std::uint64_t top = kMortonCells - 1;
    EXPECT_EQ( mortonCode( top, top, top ), ( std::uint64_t( 1 ) << 63 ) - 1 );
    Random rng( 1 );
    for ( int k = 0; k < 1000; ++k )
    {
        const std::uint64_t x = rng.next() & top, y = rng.next() & top, z = rng.next() & top;
        const std::uint64_t c = mortonCode( x, y, z );
        EXPECT_EQ( compactBits3( c ), x );
        EXPECT_EQ( compactBits3( c >> 1 ), y );
        EXPECT_EQ( compactBits3( c >> 2 ), z );
    }
}

TEST( TreeGravity, MatchesDirectSumAndImprovesAsThetaFalls )
{
    for ( bool clumpy : { false, true } )
    {
        const HostState h = ball( 4000, 500.0, 2.0, 5e11, clumpy ? 3 : 2, clumpy );
        const Errors e5 = treeErrors( h, 0.5 ), e7 = treeErrors( h, 0.7 ), e3 = treeErrors( h, 0.3 );
        // The bounds at theta = 0.5 with quadrupoles.
        EXPECT_LT( e5.rms, 1e-3 ) << "clumpy " << clumpy;
        EXPECT_LT( e5.p99, 1e-2 ) << "clumpy " << clumpy;
        EXPECT_LT( e3.rms, e5.rms );
        EXPECT_LT( e5.rms, e7.rms );
    }
}

TEST( TreeGravity, MatchesDirectSumOnADensePile )
{
    // A settled pile's structure: spheres of radius r on a jittered close lattice inside a ball
    // (every sphere touches its neighbours; the softened near field matters here).
    const double r = 10.0, big_r = 300.0;
    Random rng( 8 );
    HostState h( 0 );
    std::vector<Vec3> pts;
    for ( double x = -big_r; x <= big_r; x += 2 * r )
        for ( double y = -big_r; y <= big_r; y += 2 * r )
            for ( double z = -big_r; z <= big_r; z += 2 * r )
                if ( x * x + y * y + z * z < big_r * big_r )
                    pts.push_back( Vec3( x + rng.uniform( -0.5, 0.5 ), y + rng.uniform( -0.5, 0.5 ),
                                         z + rng.uniform( -0.5, 0.5 ) ) );
    h.resize( pts.size() );
    for ( Index i = 0; i < pts.size(); ++i )
    {
        store3( h.x, i, pts[i] );
        h.radius( i ) = r;
        h.mass( i ) = 1.2e7;
        h.id( i ) = i;
    }
    ASSERT_GT( pts.size(), 3000u );
    const Errors e = treeErrors( h, 0.5 );
    EXPECT_LT( e.rms, 1e-3 );
    EXPECT_LT( e.p99, 1e-2 );
}

TEST( TreeGravity, UniformBallInteriorAndExteriorField )
{
    // N = 20000 equal points in a ball of radius R. Inside, the radial field is G M(<r) / r^2; a
    // single point is noisy (its nearest neighbours, ~60 m away, add ~10% with random direction),
    // so the ratio is averaged over the ~7000 particles in 0.3R < r < 0.7R (noise ~0.2%): 1%.
    // Outside, G M / r^2 averaged over 32 probes on a sphere of 2R (the dipole of the sampled
    // centre of mass, ~R/sqrt(N), cancels in the average): 0.5%.
    const Index n = 20000, probes = 32;
    const double big_r = 1000.0, mass = 1e12;
    HostState h = ball( n, big_r, 1.0, mass, 4 );
    HostState all( n + probes );
    for ( Index i = 0; i < n; ++i )
    {
        for ( int d = 0; d < 3; ++d )
            all.x( i, d ) = h.x( i, d );
        all.mass( i ) = mass / double( n );
        all.radius( i ) = 1.0;
        all.id( i ) = i;
    }
    Random rng( 5 );
    for ( Index k = n; k < n + probes; ++k )
    {
        Vec3 u( rng.uniform( -1, 1 ), rng.uniform( -1, 1 ), rng.uniform( -1, 1 ) );
        u = ( 2.0 * big_r / norm( u ) ) * u;
        store3( all.x, k, u );
        all.mass( k ) = 1e-9;
        all.radius( k ) = 1.0;
        all.id( k ) = k;
    }
    State s = copyState<test::MemSpace>( all );
    AccView acc( "acc", n + probes );
    PhiView phi( "phi", n + probes );
    TreeGravity<test::ExecSpace> tree;
    tree.compute( test::ExecSpace(), s, acc, phi );
    auto a = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), acc );
    // Shell theorem for the sample itself: the field at r is G M(<r) / r^2 with the sampled
    // enclosed mass (its shot noise, ~2% at r = R/2, is then not an error).
    std::vector<double> radii( n );
    for ( Index i = 0; i < n; ++i )
        radii[i] = norm( load3( all.x, i ) );
    std::sort( radii.begin(), radii.end() );
    double inner = 0, outer = 0;
    int n_inner = 0;
    for ( Index i = 0; i < n + probes; ++i )
    {
        const Vec3 x = load3( all.x, i );
        const double r = norm( x );
        const double a_r = -dot( load3( a, i ), x ) / r;
        if ( i >= n )
            outer += a_r / ( units::G * mass / ( r * r ) ) / double( probes );
        else if ( r > 0.3 * big_r && r < 0.7 * big_r )
        {
            const double enclosed = double( std::lower_bound( radii.begin(), radii.end(), r ) - radii.begin() );
            inner += a_r / ( units::G * mass / double( n ) * enclosed / ( r * r ) );
            ++n_inner;
        }
    }
    EXPECT_NEAR( inner / n_inner, 1.0, 0.01 );
    EXPECT_NEAR( outer, 1.0, 0.005 );
    EXPECT_GT( tree.stats().depth, 3 );
    EXPECT_GT( tree.stats().leaves, n / 16 );
}

TEST( TreeGravity, MomentumAndPotentialEnergyMatchDirectSum )
{
    const HostState h = ball( 5000, 400.0, 2.0, 5e11, 5 );
    double pe_tree = 0, pe_direct = 0;
    treeErrors( h, 0.5, &pe_tree, &pe_direct );
    // Potential energy is a sum of N terms with errors of both signs: 1e-3 relative.
    EXPECT_NEAR( pe_tree, pe_direct, 1e-3 * std::abs( pe_direct ) );
    State s = copyState<test::MemSpace>( h );
    AccView acc( "acc", 5000 );
    PhiView phi( "phi", 5000 );
    TreeGravity<test::ExecSpace> tree;
    tree.compute( test::ExecSpace(), s, acc, phi );
    auto a = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), acc );
    Vec3 net;
    double scale = 0;
    for ( Index i = 0; i < 5000; ++i )
    {
        net += h.mass( i ) * load3( a, i );
        scale += h.mass( i ) * norm( load3( a, i ) );
    }
    // The tree does not pair forces: the net force is the tree's error, below its rms (1e-3).
    EXPECT_LT( norm( net ), 1e-3 * scale );
}

#if defined( KOKKOS_ENABLE_SERIAL )
TEST( TreeGravity, SameOnSerialAndThisSpace )
{
    const HostState h = ball( 3000, 300.0, 1.0, 1e11, 6, true );
    State s = copyState<test::MemSpace>( h );
    AccView acc( "acc", 3000 );
    PhiView phi( "phi", 3000 );
    TreeGravity<test::ExecSpace>().compute( test::ExecSpace(), s, acc, phi );
    HostState hs = h;
    Kokkos::View<double* [3], Kokkos::HostSpace> acc_s( "acc_s", 3000 );
    Kokkos::View<double*, Kokkos::HostSpace> phi_s( "phi_s", 3000 );
    TreeGravity<Kokkos::Serial>().compute( Kokkos::Serial(), hs, acc_s, phi_s );
    auto a = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), acc );
    for ( Index i = 0; i < 3000; ++i )
        for ( int d = 0; d < 3; ++d )
        {
            // Host spaces: bitwise (deterministic sort, fixed traversal order); GPUs: round-off (FMA).
            if ( std::is_same<test::MemSpace, Kokkos::HostSpace>::value )
                ASSERT_EQ( a( i, d ), acc_s( i, d ) );
            else
                ASSERT_NEAR( a( i, d ), acc_s( i, d ), 1e-12 * std::abs( acc_s( i, d ) ) + 1e-300 );
        }
}
#endif
