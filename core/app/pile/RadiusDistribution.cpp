#include "RadiusDistribution.hpp"

#include <algorithm>
#include <cmath>

namespace rubble
{
namespace
{
// int_a^b r^p dr
double powerIntegral( double a, double b, double p )
{
    return std::abs( p + 1.0 ) < 1e-12 ? std::log( b / a )
                                       : ( std::pow( b, p + 1 ) - std::pow( a, p + 1 ) ) / ( p + 1 );
}
} // namespace

double RadiusDistribution::cdf( double r ) const
{
    if ( monodisperse() )
        return r < r_min ? 0.0 : 1.0;
    r = std::clamp( r, r_min, r_max );
    return powerIntegral( r_min, r, exponent ) / powerIntegral( r_min, r_max, exponent );
}

double RadiusDistribution::sample( Random& rng ) const
{
    if ( monodisperse() )
        return r_min;
    const double u = rng.uniform();
    const double p = exponent + 1.0;
    if ( std::abs( p ) < 1e-12 )
        return r_min * std::pow( r_max / r_min, u );
    const double a = std::pow( r_min, p ), b = std::pow( r_max, p );
    return std::clamp( std::pow( a + u * ( b - a ), 1.0 / p ), r_min, r_max );
}

double RadiusDistribution::mean( int power ) const
{
    if ( monodisperse() )
        return std::pow( r_min, power );
    return powerIntegral( r_min, r_max, exponent + power ) / powerIntegral( r_min, r_max, exponent );
}
} // namespace rubble
