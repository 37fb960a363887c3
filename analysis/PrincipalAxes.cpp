#include "PrincipalAxes.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <limits>

namespace rubble
{
PrincipalAxes computePrincipalAxes( const HostState& p )
{
    PrincipalAxes out;
    const Index n = p.numOwned();
    if ( n == 0 )
        return out;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    double mass = 0.0;
    for ( Index i = 0; i < n; ++i )
    {
        c += p.mass( i ) * Eigen::Vector3d( p.x( i, 0 ), p.x( i, 1 ), p.x( i, 2 ) );
        mass += p.mass( i );
    }
    c /= mass;
    // Inertia tensor: point masses about c plus each sphere's own isotropic inertia.
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    for ( Index i = 0; i < n; ++i )
    {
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
} // namespace rubble
