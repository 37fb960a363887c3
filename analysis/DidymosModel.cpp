#include "DidymosModel.hpp"

#include "core/Units.hpp"

#include <cmath>

namespace rubble
{
namespace
{
double volumeFor( const DidymosLikeParams& p, double n )
{
    return 2.0 * units::pi * p.a * p.b * p.c * std::tgamma( 1.0 + 1.0 / n ) * std::tgamma( 1.0 + 2.0 / n ) /
           std::tgamma( 1.0 + 3.0 / n );
}
} // namespace

double didymosLikeExponent( const DidymosLikeParams& p )
{
    double lo = 1.0, hi = 8.0; // the volume grows with n
    for ( int it = 0; it < 200; ++it )
    {
        const double mid = 0.5 * ( lo + hi );
        ( volumeFor( p, mid ) < p.volume ? lo : hi ) = mid;
    }
    return 0.5 * ( lo + hi );
}

TriangleMesh makeSuperellipsoidMesh( double a, double b, double c, double n, int n_lon, int n_lat )
{
    TriangleMesh m;
    m.source = "superellipsoid of revolution (a, b, c = " + std::to_string( a ) + ", " + std::to_string( b ) + ", " +
               std::to_string( c ) + " m, n = " + std::to_string( n ) + ")";
    auto spow = []( double s, double e ) { return std::copysign( std::pow( std::abs( s ), e ), s ); };
    // Vertex 0: south pole; rings j = 1..n_lat-1 from south to north; last: north pole.
    m.vertices.emplace_back( 0.0, 0.0, -c );
    for ( int j = 1; j < n_lat; ++j )
    {
        const double psi = -0.5 * units::pi + units::pi * j / n_lat;
        const double rho = std::pow( std::cos( psi ), 2.0 / n ), z = c * spow( std::sin( psi ), 2.0 / n );
        for ( int i = 0; i < n_lon; ++i )
        {
            const double phi = 2.0 * units::pi * i / n_lon;
            // On the ellipse (x/a)^2 + (y/b)^2 = rho^2.
            m.vertices.emplace_back( a * rho * std::cos( phi ), b * rho * std::sin( phi ), z );
        }
    }
    const int north = static_cast<int>( m.vertices.size() );
    m.vertices.emplace_back( 0.0, 0.0, c );
    auto ring = [&]( int j, int i ) { return 1 + ( j - 1 ) * n_lon + ( i % n_lon ); };
    // Counter-clockwise seen from outside: longitude increases eastward (x toward y), latitude north.
    for ( int i = 0; i < n_lon; ++i )
        m.facets.push_back( { 0, ring( 1, i + 1 ), ring( 1, i ) } );
    for ( int j = 1; j + 1 < n_lat; ++j )
        for ( int i = 0; i < n_lon; ++i )
        {
            m.facets.push_back( { ring( j, i ), ring( j, i + 1 ), ring( j + 1, i + 1 ) } );
            m.facets.push_back( { ring( j, i ), ring( j + 1, i + 1 ), ring( j + 1, i ) } );
        }
    for ( int i = 0; i < n_lon; ++i )
        m.facets.push_back( { north, ring( n_lat - 1, i ), ring( n_lat - 1, i + 1 ) } );
    return m;
}

TriangleMesh makeDidymosLike( const DidymosLikeParams& p )
{
    const double n = didymosLikeExponent( p );
    TriangleMesh m = makeSuperellipsoidMesh( p.a, p.b, p.c, n, p.n_lon, p.n_lat );
    m.source = "embedded Didymos-like shape (" + m.source + ")";
    // Scale so that the polyhedron's volume is exact (the inscribed mesh is ~1e-3 smaller).
    const double v_mesh = computeMassProperties( m ).volume;
    const double s = std::cbrt( p.volume / v_mesh );
    for ( auto& v : m.vertices )
        v *= s;
    return m;
}
} // namespace rubble
