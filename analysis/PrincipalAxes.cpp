#include "PrincipalAxes.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

namespace rubble
{
PrincipalAxes computePrincipalAxes( const HostState& p, const std::vector<std::uint8_t>* include )
{
    PrincipalAxes out;
    const Index n = p.numOwned();
    auto counts = [&]( Index i ) { return !include || ( *include )[i] != 0; };
    Index counted = 0;
    for ( Index i = 0; i < n; ++i )
        counted += counts( i ) ? 1 : 0;
    if ( counted == 0 )
        return out;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    double mass = 0.0;
    for ( Index i = 0; i < n; ++i )
    {
        if ( !counts( i ) )
            continue;
        c += p.mass( i ) * Eigen::Vector3d( p.x( i, 0 ), p.x( i, 1 ), p.x( i, 2 ) );
        mass += p.mass( i );
    }
    c /= mass;
    // Inertia tensor: point masses about c plus each sphere's own isotropic inertia.
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for ( Index i = 0; i < n; ++i )
    {
        if ( !counts( i ) )
            continue;
        const Eigen::Vector3d r = Eigen::Vector3d( p.x( i, 0 ), p.x( i, 1 ), p.x( i, 2 ) ) - c;
        inertia += p.mass( i ) * ( r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose() ) +
                   p.inertia( i ) * Eigen::Matrix3d::Identity();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver( inertia );
    for ( int k = 0; k < 3; ++k )
    {
        out.centre[k] = c[k];
        out.moments[k] = solver.eigenvalues()[k];
        Eigen::Vector3d axis = solver.eigenvectors().col( k );
        // Sign convention: the largest component positive (stable output).
        int big = 0;
        axis.cwiseAbs().maxCoeff( &big );
        if ( axis[big] < 0 )
            axis = -axis;
        for ( int d = 0; d < 3; ++d )
            out.axes[k][d] = axis[d];
    }
    for ( int k = 0; k < 3; ++k )
    {
        const Eigen::Vector3d axis( out.axes[k][0], out.axes[k][1], out.axes[k][2] );
        double lo = std::numeric_limits<double>::max(), hi = -lo;
        for ( Index i = 0; i < n; ++i )
        {
            if ( !counts( i ) )
                continue;
            const double s = axis.dot( Eigen::Vector3d( p.x( i, 0 ), p.x( i, 1 ), p.x( i, 2 ) ) - c );
            lo = std::min( lo, s - p.radius( i ) );
            hi = std::max( hi, s + p.radius( i ) );
        }
        out.extent[k] = hi - lo;
    }
    // The smallest moment belongs to the longest axis: sorting extents descending keeps a >= b >= c.
    std::sort( out.extent.begin(), out.extent.end(), std::greater<double>() );
    return out;
}
namespace
{
// Squared semi-axis of the equivalent ellipsoid along principal axis k (up to a common factor).
double ellipsoidAxis2( const std::array<double, 3>& I, int k )
{
    return std::max( 0.0, I[( k + 1 ) % 3] + I[( k + 2 ) % 3] - I[k] );
}
} // namespace

double PrincipalAxes::ellipsoidRatioBA() const
{
    return std::sqrt( ellipsoidAxis2( moments, 1 ) / ellipsoidAxis2( moments, 0 ) );
}

double PrincipalAxes::ellipsoidRatioCA() const
{
    return std::sqrt( ellipsoidAxis2( moments, 2 ) / ellipsoidAxis2( moments, 0 ) );
}
} // namespace rubble
