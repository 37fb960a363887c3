#include "BodyFrame.hpp"

#include <Eigen/Dense>

#include <cmath>

namespace rubble
{
BodyFrame bodyFrame( const double* s )
{
    BodyFrame f;
    f.mass = s[0];
    if ( !( f.mass > 0 ) )
        return f;
    const Vec3 c( s[1] / f.mass, s[2] / f.mass, s[3] / f.mass ), p( s[4], s[5], s[6] ), l( s[7], s[8], s[9] );
    f.centre = c;
    f.velocity = ( 1.0 / f.mass ) * p;
    f.angular_momentum = l - cross( c, p ); // about the centre of mass
    // Second moments about the centre: S_c = S - M c c^T; I = tr(S_c) 1 - S_c + (sum I_i) 1.
    Eigen::Matrix3d S;
    S << s[10], s[13], s[14], s[13], s[11], s[15], s[14], s[15], s[12];
    const Eigen::Vector3d ce( c.x, c.y, c.z );
    S -= f.mass * ce * ce.transpose();
    const Eigen::Matrix3d I = ( S.trace() + s[16] ) * Eigen::Matrix3d::Identity() - S;
    for ( int i = 0; i < 3; ++i )
        for ( int j = 0; j < 3; ++j )
            f.inertia[i][j] = I( i, j );
    const Eigen::Vector3d w =
        I.ldlt().solve( Eigen::Vector3d( f.angular_momentum.x, f.angular_momentum.y, f.angular_momentum.z ) );
    f.omega = Vec3( w( 0 ), w( 1 ), w( 2 ) );
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig( I );
    for ( int k = 0; k < 3; ++k )
    {
        f.moments[k] = eig.eigenvalues()( k );
        const auto a = eig.eigenvectors().col( k );
        f.axes[k] = Vec3( a( 0 ), a( 1 ), a( 2 ) );
    }
    return f;
}

std::array<double, 9> rotationMatrix( const Vec3& a )
{
    const double th = norm( a );
    if ( th == 0.0 )
        return { 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    const Vec3 u = ( 1.0 / th ) * a;
    const double c = std::cos( th ), s = std::sin( th ), t = 1.0 - c;
    return { t * u.x * u.x + c,       t * u.x * u.y - s * u.z, t * u.x * u.z + s * u.y,
             t * u.x * u.y + s * u.z, t * u.y * u.y + c,       t * u.y * u.z - s * u.x,
             t * u.x * u.z - s * u.y, t * u.y * u.z + s * u.x, t * u.z * u.z + c };
}

std::array<double, 9> matmul( const std::array<double, 9>& a, const std::array<double, 9>& b )
{
    std::array<double, 9> c{};
    for ( int i = 0; i < 3; ++i )
        for ( int j = 0; j < 3; ++j )
            for ( int k = 0; k < 3; ++k )
                c[3 * i + j] += a[3 * i + k] * b[3 * k + j];
    return c;
}
} // namespace rubble
