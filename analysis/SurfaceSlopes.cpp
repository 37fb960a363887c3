#include "SurfaceSlopes.hpp"

#include "PolyhedronGravity.hpp"

#include "core/Units.hpp"

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rubble
{
SlopeMap computeSlopes( const TriangleMesh& mesh, double rho, double period_h )
{
    const PolyhedronGravity gravity( mesh, rho );
    const double w = period_h > 0 ? 2.0 * units::pi / ( period_h * units::hour_s ) : 0.0;
    SlopeMap s;
    s.period_h = period_h;
    s.bulk_density = rho;
    const std::size_t nf = mesh.facets.size();
    s.slope_deg.resize( nf );
    s.g_eff_m_s2.resize( nf );
    s.area_m2.resize( nf );
    s.centroid.resize( nf );
    // O(F^2) in all (each facet sees every edge and facet): facets in parallel on the host threads.
    Kokkos::parallel_for( "rubble::surface_slopes", Kokkos::RangePolicy<Kokkos::DefaultHostExecutionSpace>( 0, nf ),
                          [&]( std::size_t f )
                          {
                              const auto& t = mesh.facets[f];
                              const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
                              const Vec3 nn = cross( b - a, c - a );
                              const double area2 = norm( nn );
                              const Vec3 n = ( 1.0 / area2 ) * nn;
                              const Vec3 x = ( 1.0 / 3.0 ) * ( a + b + c );
                              const Vec3 g = gravity.at( x ).acceleration + w * w * Vec3( x.x, x.y, 0.0 );
                              const double gn = norm( g );
                              s.slope_deg[f] =
                                  std::acos( std::clamp( -dot( n, g ) / gn, -1.0, 1.0 ) ) * 180.0 / units::pi;
                              s.g_eff_m_s2[f] = gn;
                              s.area_m2[f] = 0.5 * area2;
                              s.centroid[f] = x;
                          } );
    const double total_area = std::accumulate( s.area_m2.begin(), s.area_m2.end(), 0.0 );
    std::vector<std::size_t> order( nf );
    std::iota( order.begin(), order.end(), 0 );
    std::sort( order.begin(), order.end(), [&]( auto i, auto j ) { return s.slope_deg[i] < s.slope_deg[j]; } );
    double cum = 0;
    bool have_median = false, have_p90 = false;
    for ( std::size_t k : order )
    {
        const double a = s.area_m2[k] / total_area;
        s.mean_deg += a * s.slope_deg[k];
        cum += a;
        if ( !have_median && cum >= 0.5 )
        {
            s.median_deg = s.slope_deg[k];
            have_median = true;
        }
        if ( !have_p90 && cum >= 0.9 )
        {
            s.p90_deg = s.slope_deg[k];
            have_p90 = true;
        }
        s.area_fraction_above_30 += s.slope_deg[k] > 30 ? a : 0.0;
        s.area_fraction_above_45 += s.slope_deg[k] > 45 ? a : 0.0;
        s.area_fraction_above_90 += s.slope_deg[k] > 90 ? a : 0.0;
    }
    s.max_deg = nf ? s.slope_deg[order.back()] : 0.0;
    return s;
}

std::vector<double> slopeHistogram( const SlopeMap& s, double bin_deg )
{
    const std::size_t nb = static_cast<std::size_t>( std::ceil( 180.0 / bin_deg ) );
    std::vector<double> h( nb, 0.0 );
    const double total = std::accumulate( s.area_m2.begin(), s.area_m2.end(), 0.0 );
    for ( std::size_t f = 0; f < s.slope_deg.size(); ++f )
        h[std::min( nb - 1, static_cast<std::size_t>( s.slope_deg[f] / bin_deg ) )] += s.area_m2[f] / total;
    return h;
}
} // namespace rubble
