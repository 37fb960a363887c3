#include "MeshIntegrity.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <unordered_map>

namespace rubble
{
std::vector<int> meshComponents( const TriangleMesh& mesh, int& count )
{
    const std::size_t nf = mesh.facets.size();
    std::vector<std::size_t> parent( nf );
    std::iota( parent.begin(), parent.end(), std::size_t( 0 ) );
    auto find = [&]( std::size_t f )
    {
        while ( parent[f] != f )
            f = parent[f] = parent[parent[f]];
        return f;
    };
    std::map<std::pair<int, int>, std::size_t> edge_owner; // undirected edge -> first facet on it
    for ( std::size_t f = 0; f < nf; ++f )
        for ( int k = 0; k < 3; ++k )
        {
            const int a = mesh.facets[f][k], b = mesh.facets[f][( k + 1 ) % 3];
            auto [it, fresh] = edge_owner.emplace( std::minmax( a, b ), f );
            if ( !fresh )
                parent[find( f )] = find( it->second );
        }
    std::vector<int> component( nf, -1 );
    std::unordered_map<std::size_t, int> id;
    for ( std::size_t f = 0; f < nf; ++f )
    {
        auto [it, fresh] = id.emplace( find( f ), static_cast<int>( id.size() ) );
        component[f] = it->second;
    }
    count = static_cast<int>( id.size() );
    return component;
}

bool segmentCrossesTriangle( const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c )
{
    const Vec3 d = q - p, e1 = b - a, e2 = c - a;
    const Vec3 h = cross( d, e2 );
    const double det = dot( e1, h );
    const double scale = norm( d ) * norm( e1 ) * norm( e2 );
    if ( std::abs( det ) <= 1e-12 * scale ) // parallel or coplanar: not a crossing
        return false;
    const double inv = 1.0 / det;
    const Vec3 s = p - a;
    const double u = dot( s, h ) * inv;
    const Vec3 g = cross( s, e1 );
    const double v = dot( d, g ) * inv;
    const double t = dot( e2, g ) * inv;
    constexpr double tol = 1e-9;
    return u > tol && v > tol && u + v < 1.0 - tol && t > tol && t < 1.0 - tol;
}

std::pair<long, long> firstCrossingFacets( const TriangleMesh& mesh )
{
    const auto& V = mesh.vertices;
    const std::size_t nf = mesh.facets.size();
    if ( nf < 2 )
        return { -1, -1 };
    // Grid cell: twice the mean edge length.
    double edge = 0;
    Vec3 lo = V[0], hi = V[0];
    for ( const auto& x : V )
        for ( int k = 0; k < 3; ++k )
        {
            lo[k] = std::min( lo[k], x[k] );
            hi[k] = std::max( hi[k], x[k] );
        }
    for ( const auto& f : mesh.facets )
        edge += norm( V[f[1]] - V[f[0]] ) + norm( V[f[2]] - V[f[1]] ) + norm( V[f[0]] - V[f[2]] );
    const double cell = std::max( 2.0 * edge / ( 3.0 * double( nf ) ), 1e-300 );
    auto index = [&]( double x, int k ) { return static_cast<long>( std::floor( ( x - lo[k] ) / cell ) ); };
    std::unordered_map<long long, std::vector<std::size_t>> bins;
    const long long nx = index( hi[0], 0 ) + 1, ny = index( hi[1], 1 ) + 1;
    for ( std::size_t f = 0; f < nf; ++f )
    {
        long b0[3], b1[3];
        for ( int k = 0; k < 3; ++k )
        {
            const double m0 = std::min( { V[mesh.facets[f][0]][k], V[mesh.facets[f][1]][k], V[mesh.facets[f][2]][k] } );
            const double m1 = std::max( { V[mesh.facets[f][0]][k], V[mesh.facets[f][1]][k], V[mesh.facets[f][2]][k] } );
            b0[k] = index( m0, k );
            b1[k] = index( m1, k );
        }
        for ( long i = b0[0]; i <= b1[0]; ++i )
            for ( long j = b0[1]; j <= b1[1]; ++j )
                for ( long l = b0[2]; l <= b1[2]; ++l )
                    bins[( l * ny + j ) * nx + i].push_back( f );
    }
    auto crosses = [&]( std::size_t f, std::size_t g )
    {
        const auto &F = mesh.facets[f], &G = mesh.facets[g];
        for ( int k = 0; k < 3; ++k )
        {
            if ( segmentCrossesTriangle( V[F[k]], V[F[( k + 1 ) % 3]], V[G[0]], V[G[1]], V[G[2]] ) )
                return true;
            if ( segmentCrossesTriangle( V[G[k]], V[G[( k + 1 ) % 3]], V[F[0]], V[F[1]], V[F[2]] ) )
                return true;
        }
        return false;
    };
    std::pair<long, long> first{ -1, -1 };
    for ( const auto& [key, list] : bins )
        for ( std::size_t a = 0; a < list.size(); ++a )
            for ( std::size_t b = a + 1; b < list.size(); ++b )
            {
                const std::size_t f = std::min( list[a], list[b] ), g = std::max( list[a], list[b] );
                if ( first.first >= 0 &&
                     ( long( f ) > first.first || ( long( f ) == first.first && long( g ) >= first.second ) ) )
                    continue;
                bool shared = false;
                for ( int i = 0; i < 3; ++i )
                    for ( int j = 0; j < 3; ++j )
                        shared = shared || mesh.facets[f][i] == mesh.facets[g][j];
                if ( !shared && crosses( f, g ) )
                    first = { long( f ), long( g ) };
            }
    return first;
}
} // namespace rubble
