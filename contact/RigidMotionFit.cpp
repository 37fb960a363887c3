#include "RigidMotionFit.hpp"

#include "Backends.hpp"

#include <algorithm>
#include <cmath>

namespace rubble
{
namespace
{
using Mat3 = double[3][3];

double det3( const Mat3& a )
{
    return a[0][0] * ( a[1][1] * a[2][2] - a[1][2] * a[2][1] ) - a[0][1] * ( a[1][0] * a[2][2] - a[1][2] * a[2][0] ) +
           a[0][2] * ( a[1][0] * a[2][1] - a[1][1] * a[2][0] );
}

// inv_t = (a^-1)^T = cof(a) / det(a).
void inverseTranspose( const Mat3& a, double det, Mat3& inv_t )
{
    for ( int r = 0; r < 3; ++r )
        for ( int c = 0; c < 3; ++c )
        {
            const int r1 = ( r + 1 ) % 3, r2 = ( r + 2 ) % 3, c1 = ( c + 1 ) % 3, c2 = ( c + 2 ) % 3;
            inv_t[r][c] = ( a[r1][c1] * a[r2][c2] - a[r1][c2] * a[r2][c1] ) / det;
        }
}
} // namespace

RigidMotion rigidMotionFromSums( double n, const Vec3& o, const double s0[3], const double s[3], const double m[3][3] )
{
    RigidMotion motion;
    if ( n < 3 )
        return motion;
    motion.c0 = o + Vec3( s0[0], s0[1], s0[2] ) * ( 1.0 / n );
    motion.c = o + Vec3( s[0], s[1], s[2] ) * ( 1.0 / n );
    // The cross-covariance about the centroids, H = sum a b^T (a = x0 - c0, b = x - c); the rotation
    // minimising sum |R a - b|^2 is the orthogonal polar factor of H^T (Kabsch), found by Newton's
    // iteration X <- (X + X^-T) / 2 (Higham 1986), which converges quadratically from X = H^T / |H|.
    Mat3 X;
    double scale = 0.0;
    for ( int r = 0; r < 3; ++r )
        for ( int c = 0; c < 3; ++c )
        {
            X[c][r] = m[r][c] - s0[r] * s[c] / n;
            scale = std::max( scale, std::abs( X[c][r] ) );
        }
    if ( !( scale > 0.0 ) || !std::isfinite( scale ) )
        return motion;
    for ( auto& row : X )
        for ( double& v : row )
            v /= scale;
    for ( int iter = 0; iter < 50; ++iter )
    {
        const double det = det3( X );
        // A nearly singular H (all particles on a plane or a line) has no unique rotation, and a
        // negative determinant is a reflection: keep the plain test (R = I, valid = false).
        if ( !( std::abs( det ) > 1e-12 ) )
            return motion;
        Mat3 inv_t;
        inverseTranspose( X, det, inv_t );
        double change = 0.0;
        for ( int r = 0; r < 3; ++r )
            for ( int c = 0; c < 3; ++c )
            {
                const double next = 0.5 * ( X[r][c] + inv_t[r][c] );
                change = std::max( change, std::abs( next - X[r][c] ) );
                X[r][c] = next;
            }
        if ( change < 1e-15 )
            break;
    }
    if ( !( det3( X ) > 0.5 ) ) // a reflection, or not converged
        return motion;
    // Distances are kept only by an orthogonal R: accept the factor if X^T X = I to 1e-12 (a pair
    // 1 km apart then maps to within 1e-9 m of its distance, far inside any skin).
    for ( int r = 0; r < 3; ++r )
        for ( int c = 0; c < 3; ++c )
        {
            const double g = X[0][r] * X[0][c] + X[1][r] * X[1][c] + X[2][r] * X[2][c];
            if ( !( std::abs( g - ( r == c ? 1.0 : 0.0 ) ) < 1e-12 ) )
                return motion;
        }
    for ( int r = 0; r < 3; ++r )
        for ( int c = 0; c < 3; ++c )
            motion.R[r][c] = X[r][c];
    motion.valid = true;
    return motion;
}

template <class ExecSpace>
RigidMotion RigidMotionFit<ExecSpace>::fit( const ExecSpace& space, const Vec3View& x0, const Vec3View& x, Index n )
{
    if ( n < 3 )
        return RigidMotion{};
    const Index nb = ( n + kBlock - 1 ) / kBlock;
    if ( _blocks.extent( 0 ) != nb ) // (exactly nb rows: the host copy below is then of a contiguous View)
        _blocks = Kokkos::View<double* [18], MemSpace>(
            Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::RigidMotionFit::blocks" ), nb );
    auto blocks = _blocks;
    Kokkos::parallel_for(
        "rubble::RigidMotionFit::blockSums", Kokkos::RangePolicy<ExecSpace>( space, 0, nb ),
        KOKKOS_LAMBDA( const Index b ) {
            // Relative to particle 0 at the build, so that the sums start near zero.
            const Vec3 o = load3( x0, 0 );
            double v[15] = {};
            const Index end = ( b + 1 ) * kBlock < n ? ( b + 1 ) * kBlock : n;
            for ( Index i = b * kBlock; i < end; ++i )
            {
                const Vec3 a = load3( x0, i ) - o, c = load3( x, i ) - o;
                for ( int d = 0; d < 3; ++d )
                {
                    v[d] += a[d];
                    v[3 + d] += c[d];
                    for ( int e = 0; e < 3; ++e )
                        v[6 + 3 * d + e] += a[d] * c[e];
                }
            }
            for ( int k = 0; k < 15; ++k )
                blocks( b, k ) = v[k];
            for ( int d = 0; d < 3; ++d )
                blocks( b, 15 + d ) = o[d];
        } );
    auto hb = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _blocks );
    double s0[3] = {}, s[3] = {}, m[3][3] = {};
    for ( Index b = 0; b < nb; ++b ) // in block order: the same bits for any thread count
        for ( int d = 0; d < 3; ++d )
        {
            s0[d] += hb( b, d );
            s[d] += hb( b, 3 + d );
            for ( int e = 0; e < 3; ++e )
                m[d][e] += hb( b, 6 + 3 * d + e );
        }
    return rigidMotionFromSums( double( n ), Vec3( hb( 0, 15 ), hb( 0, 16 ), hb( 0, 17 ) ), s0, s, m );
}

template <class ExecSpace>
TwoLargest RigidMotionFit<ExecSpace>::largestResiduals( const ExecSpace& space, const Vec3View& x0, const Vec3View& x,
                                                        Index n, const RigidMotion& motion,
                                                        const Kokkos::View<const std::uint8_t*, MemSpace>& skip )
{
    const RigidMotion f = motion; // (captured by value)
    const bool skipping = skip.extent( 0 ) > 0;
    TwoLargest d2;
    Kokkos::parallel_reduce(
        "rubble::RigidMotionFit::largestResiduals", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index i, TwoLargest& acc ) {
            if ( !skipping || !skip( i ) )
                acc.add( residual2( f, load3( x, i ), load3( x0, i ) ) );
        },
        d2 );
    return d2.roots();
}

RUBBLE_INSTANTIATE_FOR_BACKENDS( RigidMotionFit )
} // namespace rubble
