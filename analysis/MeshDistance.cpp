#include "MeshDistance.hpp"

#include "core/Units.hpp"

#include <algorithm>
#include <cmath>
#include <map>

namespace rubble
{
namespace
{
// Closest point on triangle abc to p (Ericson, Real-Time Collision Detection, 5.1.5). feature:
// 0..2 = vertex a, b, c; 3..5 = edge ab, bc, ca; 6 = face interior.
Vec3 closestOnTriangle( const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, int& feature )
{
    const Vec3 ab = b - a, ac = c - a, ap = p - a;
    const double d1 = dot( ab, ap ), d2 = dot( ac, ap );
    if ( d1 <= 0 && d2 <= 0 )
    {
        feature = 0;
        return a;
    }
    const Vec3 bp = p - b;
    const double d3 = dot( ab, bp ), d4 = dot( ac, bp );
    if ( d3 >= 0 && d4 <= d3 )
    {
        feature = 1;
        return b;
    }
    const double vc = d1 * d4 - d3 * d2;
    if ( vc <= 0 && d1 >= 0 && d3 <= 0 )
    {
        feature = 3;
        return a + ( d1 / ( d1 - d3 ) ) * ab;
    }
    const Vec3 cp = p - c;
    const double d5 = dot( ab, cp ), d6 = dot( ac, cp );
    if ( d6 >= 0 && d5 <= d6 )
    {
        feature = 2;
        return c;
    }
    const double vb = d5 * d2 - d1 * d6;
    if ( vb <= 0 && d2 >= 0 && d6 <= 0 )
    {
        feature = 5;
        return a + ( d2 / ( d2 - d6 ) ) * ac;
    }
    const double va = d3 * d6 - d5 * d4;
    if ( va <= 0 && ( d4 - d3 ) >= 0 && ( d5 - d6 ) >= 0 )
    {
        feature = 4;
        return b + ( ( d4 - d3 ) / ( ( d4 - d3 ) + ( d5 - d6 ) ) ) * ( c - b );
    }
    feature = 6;
    const double denom = 1.0 / ( va + vb + vc );
    return a + ( vb * denom ) * ab + ( vc * denom ) * ac;
}

double boxDistance2( const Vec3& p, const Vec3& lo, const Vec3& hi )
{
    double d2 = 0;
    for ( int d = 0; d < 3; ++d )
    {
        const double e = std::max( { lo[d] - p[d], 0.0, p[d] - hi[d] } );
        d2 += e * e;
    }
    return d2;
}

Vec3 unit( const Vec3& a ) { return ( 1.0 / norm( a ) ) * a; }
} // namespace

MeshDistance::MeshDistance( const TriangleMesh& mesh ) : _v( mesh.vertices ), _f( mesh.facets )
{
    const std::size_t nf = _f.size();
    _face_n.resize( nf );
    _edge_n.assign( nf, {} );
    _vertex_n.assign( _v.size(), Vec3() );
    _centre.resize( nf );
    std::map<std::pair<int, int>, Vec3> edge_sum;
    for ( std::size_t f = 0; f < nf; ++f )
    {
        const auto& t = _f[f];
        _face_n[f] = unit( cross( _v[t[1]] - _v[t[0]], _v[t[2]] - _v[t[0]] ) );
        _centre[f] = ( 1.0 / 3.0 ) * ( _v[t[0]] + _v[t[1]] + _v[t[2]] );
        for ( int k = 0; k < 3; ++k )
        {
            const int a = t[k], b = t[( k + 1 ) % 3], c = t[( k + 2 ) % 3];
            const double angle =
                std::acos( std::clamp( dot( unit( _v[b] - _v[a] ), unit( _v[c] - _v[a] ) ), -1.0, 1.0 ) );
            _vertex_n[a] += angle * _face_n[f];
            edge_sum[{ std::min( a, b ), std::max( a, b ) }] += _face_n[f];
        }
    }
    for ( std::size_t f = 0; f < nf; ++f )
        for ( int k = 0; k < 3; ++k )
        {
            const int a = _f[f][k], b = _f[f][( k + 1 ) % 3];
            _edge_n[f][k] = edge_sum[{ std::min( a, b ), std::max( a, b ) }];
        }
    _order.resize( nf );
    for ( std::size_t f = 0; f < nf; ++f )
        _order[f] = static_cast<int>( f );
    _nodes.reserve( 2 * nf / 4 + 2 );
    build( 0, static_cast<int>( nf ) );
}

int MeshDistance::build( int begin, int end )
{
    const int id = static_cast<int>( _nodes.size() );
    _nodes.emplace_back();
    Vec3 lo( INFINITY, INFINITY, INFINITY ), hi( -INFINITY, -INFINITY, -INFINITY );
    Vec3 clo = lo, chi = hi;
    for ( int k = begin; k < end; ++k )
    {
        for ( int j = 0; j < 3; ++j )
            for ( int d = 0; d < 3; ++d )
            {
                lo[d] = std::min( lo[d], _v[_f[_order[k]][j]][d] );
                hi[d] = std::max( hi[d], _v[_f[_order[k]][j]][d] );
            }
        for ( int d = 0; d < 3; ++d )
        {
            clo[d] = std::min( clo[d], _centre[_order[k]][d] );
            chi[d] = std::max( chi[d], _centre[_order[k]][d] );
        }
    }
    _nodes[id].lo = lo;
    _nodes[id].hi = hi;
    if ( end - begin <= 4 )
    {
        _nodes[id].begin = begin;
        _nodes[id].end = end;
        return id;
    }
    const Vec3 span = chi - clo;
    const int axis = span.x >= span.y && span.x >= span.z ? 0 : ( span.y >= span.z ? 1 : 2 );
    const int mid = ( begin + end ) / 2;
    std::nth_element( _order.begin() + begin, _order.begin() + mid, _order.begin() + end,
                      [&]( int a, int b ) { return _centre[a][axis] < _centre[b][axis]; } );
    const int left = build( begin, mid );
    const int right = build( mid, end );
    _nodes[id].left = left;
    _nodes[id].right = right;
    return id;
}

double MeshDistance::signedDistance( const Vec3& p ) const
{
    Vec3 q, n;
    return closestPoint( p, q, n );
}

double MeshDistance::closestPoint( const Vec3& p, Vec3& point, Vec3& normal ) const
{
    double best = INFINITY;
    Vec3 best_point, best_normal;
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while ( top > 0 )
    {
        const Node& n = _nodes[stack[--top]];
        if ( boxDistance2( p, n.lo, n.hi ) >= best )
            continue;
        if ( n.left < 0 )
        {
            for ( int k = n.begin; k < n.end; ++k )
            {
                const int f = _order[k];
                const auto& t = _f[f];
                int feature = 6;
                const Vec3 q = closestOnTriangle( p, _v[t[0]], _v[t[1]], _v[t[2]], feature );
                const double d2 = norm2( p - q );
                if ( d2 < best )
                {
                    best = d2;
                    best_point = q;
                    best_normal =
                        feature < 3 ? _vertex_n[t[feature]] : ( feature < 6 ? _edge_n[f][feature - 3] : _face_n[f] );
                }
            }
            continue;
        }
        // Nearer child last, so it is popped first.
        const Node &l = _nodes[n.left], &r = _nodes[n.right];
        const bool left_first = boxDistance2( p, l.lo, l.hi ) < boxDistance2( p, r.lo, r.hi );
        stack[top++] = left_first ? n.right : n.left;
        stack[top++] = left_first ? n.left : n.right;
    }
    const double d = std::sqrt( best );
    point = best_point;
    normal = unit( best_normal );
    return dot( p - best_point, best_normal ) < 0 ? -d : d;
}

double windingNumber( const TriangleMesh& mesh, const Vec3& p )
{
    // Van Oosterom & Strackee (1983) solid angle of each facet.
    double omega = 0;
    for ( const auto& t : mesh.facets )
    {
        const Vec3 a = mesh.vertices[t[0]] - p, b = mesh.vertices[t[1]] - p, c = mesh.vertices[t[2]] - p;
        const double la = norm( a ), lb = norm( b ), lc = norm( c );
        const double num = dot( a, cross( b, c ) );
        const double den = la * lb * lc + dot( a, b ) * lc + dot( b, c ) * la + dot( c, a ) * lb;
        omega += 2.0 * std::atan2( num, den );
    }
    return omega / ( 4.0 * units::pi );
}
} // namespace rubble
