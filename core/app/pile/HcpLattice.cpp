#include "HcpLattice.hpp"

#include <cmath>

namespace rubble
{
SpherePacking hcpBall( double r, double gap, double ball_radius, int group )
{
    const double d = 2.0 * r * ( 1.0 + gap );
    const double row = d * std::sqrt( 3.0 ) / 2.0, layer = d * std::sqrt( 2.0 / 3.0 );
    const int nk = static_cast<int>( std::ceil( ball_radius / layer ) ) + 1;
    const int nj = static_cast<int>( std::ceil( ball_radius / row ) ) + 2;
    const int ni = static_cast<int>( std::ceil( ball_radius / d ) ) + 2;
    SpherePacking p;
    for ( int k = -nk; k <= nk; ++k )
    {
        // B layers are shifted by (d/2, d/(2 sqrt 3)): over the holes of the A layer.
        const bool b = ( k & 1 ) != 0;
        const double ox = b ? 0.5 * d : 0.0, oy = b ? d / ( 2.0 * std::sqrt( 3.0 ) ) : 0.0;
        for ( int j = -nj; j <= nj; ++j )
            for ( int i = -ni; i <= ni; ++i )
            {
                const Vec3 x( ( i + 0.5 * ( j & 1 ) ) * d + ox, j * row + oy, k * layer );
                if ( norm2( x ) <= ball_radius * ball_radius )
                    p.add( x, r, group );
            }
    }
    return p;
}
} // namespace rubble
