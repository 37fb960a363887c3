#include "GranularStress.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rubble
{
namespace
{
void split( const std::vector<Vec3>& x, std::vector<std::size_t>& idx, std::size_t begin, std::size_t end,
            std::size_t max_leaf, std::vector<int>& group, int& next )
{
    if ( end - begin <= max_leaf )
    {
        for ( std::size_t k = begin; k < end; ++k )
            group[idx[k]] = next;
        ++next;
        return;
    }
    Vec3 lo( INFINITY, INFINITY, INFINITY ), hi( -INFINITY, -INFINITY, -INFINITY );
    for ( std::size_t k = begin; k < end; ++k )
        for ( int d = 0; d < 3; ++d )
        {
            lo[d] = std::min( lo[d], x[idx[k]][d] );
            hi[d] = std::max( hi[d], x[idx[k]][d] );
        }
    const Vec3 span = hi - lo;
    const int axis = span.x >= span.y && span.x >= span.z ? 0 : ( span.y >= span.z ? 1 : 2 );
    const std::size_t mid = ( begin + end ) / 2;
    // Ties broken by index: the partition does not depend on the input order of equal coordinates.
    std::nth_element( idx.begin() + begin, idx.begin() + mid, idx.begin() + end,
                      [&]( std::size_t a, std::size_t b )
                      { return x[a][axis] != x[b][axis] ? x[a][axis] < x[b][axis] : a < b; } );
    split( x, idx, begin, mid, max_leaf, group, next );
    split( x, idx, mid, end, max_leaf, group, next );
}

void addDyad( Tensor3& t, const Vec3& a, const Vec3& b )
{
    for ( int i = 0; i < 3; ++i )
        for ( int j = 0; j < 3; ++j )
            t[3 * i + j] += a[i] * b[j];
}
} // namespace

std::vector<int> partitionRves( const std::vector<Vec3>& x, const std::vector<std::uint8_t>& take,
                                std::size_t rve_particles )
{
    std::vector<int> group( x.size(), -1 );
    std::vector<std::size_t> idx;
    for ( std::size_t i = 0; i < x.size(); ++i )
        if ( take[i] )
            idx.push_back( i );
    int next = 0;
    if ( !idx.empty() )
        split( x, idx, 0, idx.size(),
               std::max<std::size_t>( 1, std::size_t( std::sqrt( 2.0 ) * double( rve_particles ) ) ), group, next );
    return group;
}

StressField granularStress( const std::vector<Vec3>& x, const std::vector<double>& radius,
                            const std::vector<double>& volume, const std::vector<PairForce>& contacts,
                            std::size_t rve_particles, const std::vector<std::uint8_t>& selected )
{
    const std::size_t n = x.size();
    StressField out;
    std::vector<Tensor3> moment( n, Tensor3{} ); // sum_k x^{ik} (x) f^{ik} = V_i sigma_i
    for ( const PairForce& c : contacts )
    {
        const Vec3 d = x[c.j] - x[c.i];
        const double dist = norm( d );
        if ( !( dist > 0 ) )
            continue;
        const Vec3 nij = ( 1.0 / dist ) * d;
        const double overlap = radius[c.i] + radius[c.j] - dist;
        // Contact point at the middle of the overlap: l_i = r_i - x/2 along n from i, l_j along -n.
        addDyad( moment[c.i], ( radius[c.i] - 0.5 * overlap ) * nij, c.force_i );
        addDyad( moment[c.j], -( radius[c.j] - 0.5 * overlap ) * nij, -1.0 * c.force_i );
    }
    std::vector<std::uint8_t> take( n, 0 );
    for ( std::size_t i = 0; i < n; ++i )
    {
        take[i] = volume[i] > 0 && ( selected.empty() || selected[i] );
        for ( int k = 0; k < 9; ++k )
            out.total_moment[k] += moment[i][k];
    }
    out.particle.assign( n, Tensor3{} );
    for ( std::size_t i = 0; i < n; ++i )
        if ( volume[i] > 0 )
            for ( int k = 0; k < 9; ++k )
                out.particle[i][k] = moment[i][k] / volume[i];
    out.rve = partitionRves( x, take, rve_particles );
    const int nr = n ? *std::max_element( out.rve.begin(), out.rve.end() ) + 1 : 0;
    out.rves.assign( std::max( nr, 0 ), RveStress{} );
    for ( std::size_t i = 0; i < n; ++i )
        if ( out.rve[i] >= 0 )
        {
            RveStress& r = out.rves[out.rve[i]];
            ++r.particles;
            r.centre += x[i];
            r.volume += volume[i];
            for ( int k = 0; k < 9; ++k )
                r.sigma[k] += moment[i][k];
        }
    for ( int j = 0; j < nr; ++j )
    {
        RveStress& r = out.rves[j];
        r.centre *= 1.0 / double( r.particles );
        for ( auto& v : r.sigma )
            v /= r.volume;
        Eigen::Matrix3d S, A;
        for ( int a = 0; a < 3; ++a )
            for ( int b = 0; b < 3; ++b )
            {
                S( a, b ) = 0.5 * ( r.sigma[3 * a + b] + r.sigma[3 * b + a] );
                A( a, b ) = 0.5 * ( r.sigma[3 * a + b] - r.sigma[3 * b + a] );
            }
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig( S, Eigen::EigenvaluesOnly );
        r.principal = { eig.eigenvalues()( 2 ), eig.eigenvalues()( 1 ), eig.eigenvalues()( 0 ) };
        r.antisymmetry = S.norm() > 0 ? A.norm() / S.norm() : 0.0;
        const double s1 = r.principal[0], s2 = r.principal[1], s3 = r.principal[2];
        r.p = ( s1 + s2 + s3 ) / 3.0; // Eq. 21b, compression negative
        r.s = 0.5 * ( s1 - s3 );      // Eq. 21a
        // Eq. 20 on Mohr's circle of s1, s3: theta = asin[(s3 - s1) / (s1 + s3)], defined in compression.
        const double centre = 0.5 * ( s1 + s3 );
        r.theta_deg =
            centre < 0 ? std::asin( std::clamp( -r.s / centre, -1.0, 1.0 ) ) * 180.0 / 3.14159265358979323846 : NAN;
        if ( out.rve_s_max < 0 || r.s > out.s_max )
        {
            out.s_max = r.s;
            out.rve_s_max = j;
        }
        if ( out.rve_p_max < 0 || r.p < out.p_max ) // the most compressive
        {
            out.p_max = r.p;
            out.rve_p_max = j;
        }
        if ( std::isfinite( r.theta_deg ) && ( out.rve_theta_max < 0 || r.theta_deg > out.theta_max_deg ) )
        {
            out.theta_max_deg = r.theta_deg;
            out.rve_theta_max = j;
        }
        out.antisymmetry_max = std::max( out.antisymmetry_max, r.antisymmetry );
    }
    return out;
}
} // namespace rubble
