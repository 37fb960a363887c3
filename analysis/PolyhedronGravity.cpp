#include "PolyhedronGravity.hpp"

#include "core/Error.hpp"
#include "core/Units.hpp"

#include <cmath>
#include <map>

namespace rubble
{
PolyhedronGravity::PolyhedronGravity( const TriangleMesh& mesh, double density )
    : _v( mesh.vertices ), _f( mesh.facets ), _g_rho( units::G * density )
{
    _n.resize( _f.size() );
    // For each undirected edge: the facets on either side and their in-plane outward edge normals.
    struct Side
    {
        Vec3 n, ne;
        int count = 0;
    };
    std::map<std::pair<int, int>, std::array<Side, 2>> sides;
    for ( std::size_t f = 0; f < _f.size(); ++f )
    {
        const auto& t = _f[f];
        const Vec3 n = cross( _v[t[1]] - _v[t[0]], _v[t[2]] - _v[t[0]] );
        _n[f] = ( 1.0 / norm( n ) ) * n;
        for ( int k = 0; k < 3; ++k )
        {
            const int a = t[k], b = t[( k + 1 ) % 3];
            Vec3 ne = cross( _v[b] - _v[a], _n[f] ); // in the facet plane, pointing away from it
            ne = ( 1.0 / norm( ne ) ) * ne;
            auto& s = sides[{ std::min( a, b ), std::max( a, b ) }];
            const int slot = a < b ? 0 : 1;
            s[slot].n = _n[f];
            s[slot].ne = ne;
            ++s[slot].count;
        }
    }
    for ( const auto& [key, s] : sides )
    {
        if ( s[0].count != 1 || s[1].count != 1 )
            throw InputError( "polyhedron gravity: shape model '" + mesh.source + "' is not closed at edge " +
                              std::to_string( key.first + 1 ) + " - " + std::to_string( key.second + 1 ) );
        Edge e{ key.first, key.second, {} };
        for ( int i = 0; i < 3; ++i )
            for ( int j = 0; j < 3; ++j )
                e.E[i][j] = s[0].n[i] * s[0].ne[j] + s[1].n[i] * s[1].ne[j];
        _edges.push_back( e );
    }
}

PolyhedronGravity::Field PolyhedronGravity::at( const Vec3& p ) const
{
    Vec3 g_edges, g_faces;
    double u_edges = 0, u_faces = 0, w_sum = 0;
    for ( const Edge& e : _edges )
    {
        const Vec3 ra = _v[e.a] - p, rb = _v[e.b] - p;
        const double a = norm( ra ), b = norm( rb ), len = norm( _v[e.b] - _v[e.a] );
        const double le = std::log( ( a + b + len ) / ( a + b - len ) );
        Vec3 er;
        for ( int i = 0; i < 3; ++i )
            er[i] = e.E[i][0] * ra.x + e.E[i][1] * ra.y + e.E[i][2] * ra.z;
        g_edges += le * er;
        u_edges += le * dot( ra, er );
    }
    for ( std::size_t f = 0; f < _f.size(); ++f )
    {
        const auto& t = _f[f];
        const Vec3 r1 = _v[t[0]] - p, r2 = _v[t[1]] - p, r3 = _v[t[2]] - p;
        const double l1 = norm( r1 ), l2 = norm( r2 ), l3 = norm( r3 );
        const double w = 2.0 * std::atan2( dot( r1, cross( r2, r3 ) ), l1 * l2 * l3 + l1 * dot( r2, r3 ) +
                                                                           l2 * dot( r3, r1 ) + l3 * dot( r1, r2 ) );
        const double nr = dot( _n[f], r1 );
        g_faces += ( w * nr ) * _n[f];
        u_faces += w * nr * nr;
        w_sum += w;
    }
    Field out;
    out.acceleration = -_g_rho * ( g_edges - g_faces );
    out.potential = 0.5 * _g_rho * ( u_edges - u_faces );
    out.laplacian = -_g_rho * w_sum;
    return out;
}
} // namespace rubble
