#include "SpherePacking.hpp"

#include "core/Morton.hpp"
#include "core/Units.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rubble
{
double SpherePacking::solidVolume() const
{
    double v = 0;
    for ( double r : radius )
        v += 4.0 / 3.0 * units::pi * r * r * r;
    return v;
}

SpherePacking packingFromState( const HostState& s )
{
    SpherePacking p;
    for ( Index i = 0; i < s.numOwned(); ++i )
        p.add( Vec3( s.x( i, 0 ), s.x( i, 1 ), s.x( i, 2 ) ), s.radius( i ), s.group( i ) );
    return p;
}

HostState stateFromPacking( const SpherePacking& p, const std::vector<double>& rho )
{
    HostState s( p.size() );
    for ( Index i = 0; i < p.size(); ++i )
    {
        const double r = p.radius[i];
        const double m = rho.at( static_cast<std::size_t>( p.group[i] ) ) * 4.0 / 3.0 * units::pi * r * r * r;
        for ( int d = 0; d < 3; ++d )
        {
            s.x( i, d ) = p.centre[i][d];
            s.v( i, d ) = s.omega( i, d ) = s.force( i, d ) = s.torque( i, d ) = 0.0;
        }
        s.radius( i ) = r;
        s.mass( i ) = m;
        s.inertia( i ) = 0.4 * m * r * r;
        s.id( i ) = i;
        s.group( i ) = p.group[i];
    }
    return s;
}

void sortIntoMortonOrder( SpherePacking& p )
{
    const std::size_t n = p.size();
    if ( n < 2 )
        return;
    const std::vector<std::uint64_t> code =
        mortonCodesInBoundingCube( n, [&]( std::size_t i, int d ) { return p.centre[i][d]; } );
    std::vector<std::size_t> order( n );
    std::iota( order.begin(), order.end(), std::size_t( 0 ) );
    std::sort( order.begin(), order.end(),
               [&]( std::size_t a, std::size_t b )
               {
                   if ( code[a] != code[b] )
                       return code[a] < code[b];
                   const Vec3 &xa = p.centre[a], &xb = p.centre[b];
                   for ( int d = 0; d < 3; ++d )
                       if ( xa[d] != xb[d] )
                           return xa[d] < xb[d];
                   return p.radius[a] < p.radius[b];
               } );
    SpherePacking sorted;
    sorted.centre.reserve( n );
    sorted.radius.reserve( n );
    sorted.group.reserve( n );
    for ( const std::size_t i : order )
        sorted.add( p.centre[i], p.radius[i], p.group[i] );
    p = std::move( sorted );
}

void recentre( SpherePacking& p )
{
    Vec3 c;
    double v = 0;
    for ( std::size_t i = 0; i < p.size(); ++i )
    {
        const double w = std::pow( p.radius[i], 3 );
        c += w * p.centre[i];
        v += w;
    }
    c *= 1.0 / v;
    for ( auto& x : p.centre )
        x -= c;
}

double packingFractionInBall( const SpherePacking& p, const Vec3& c, double R )
{
    double filled = 0;
    for ( std::size_t i = 0; i < p.size(); ++i )
    {
        const double r = p.radius[i], d = norm( p.centre[i] - c );
        if ( d >= R + r )
            continue;
        if ( d <= R - r )
            filled += 4.0 / 3.0 * units::pi * r * r * r;
        else if ( d <= r - R ) // the ball inside the sphere
            filled += 4.0 / 3.0 * units::pi * R * R * R;
        else // lens of two intersecting balls (radii r, R, centre distance d)
            filled += units::pi * ( R + r - d ) * ( R + r - d ) *
                      ( d * d + 2 * d * r - 3 * r * r + 2 * d * R + 6 * r * R - 3 * R * R ) / ( 12 * d );
    }
    return filled / ( 4.0 / 3.0 * units::pi * R * R * R );
}

double radiusHolding( const SpherePacking& p, double fraction )
{
    std::vector<std::size_t> order( p.size() );
    std::iota( order.begin(), order.end(), 0 );
    std::sort( order.begin(), order.end(),
               [&]( auto a, auto b ) { return norm2( p.centre[a] ) < norm2( p.centre[b] ); } );
    const double total = p.solidVolume();
    double v = 0;
    for ( auto i : order )
    {
        v += 4.0 / 3.0 * units::pi * std::pow( p.radius[i], 3 );
        if ( v >= fraction * total )
            return norm( p.centre[i] ) + p.radius[i];
    }
    return 0.0;
}
} // namespace rubble
