#include "SurfaceSlopes.hpp"

#include "PolyhedronGravity.hpp"

#include "core/Progress.hpp"
#include "core/Units.hpp"

#include <Kokkos_Core.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>

namespace rubble
{
SlopeMap computeSlopes( const TriangleMesh& mesh, double rho, double period_h, const SlopeOptions& o )
{
    const PolyhedronGravity gravity( mesh, rho );
    const double w = period_h > 0 ? 2.0 * units::pi / ( period_h * units::hour_s ) : 0.0;
    SlopeMap s;
    s.period_h = period_h;
    s.bulk_density = rho;
    const std::size_t nf = mesh.facets.size();
    s.slope_deg.assign( nf, NAN );
    s.g_eff_m_s2.assign( nf, NAN );
    s.area_m2.resize( nf );
    s.centroid.resize( nf );
    for ( std::size_t f = 0; f < nf; ++f )
    {
        const auto& t = mesh.facets[f];
        const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
        s.area_m2[f] = 0.5 * norm( cross( b - a, c - a ) );
        s.centroid[f] = ( 1.0 / 3.0 ) * ( a + b + c );
    }
    std::vector<std::size_t> eval;
    const std::size_t stride = o.sample_facets > 0 && o.sample_facets < nf ? nf / o.sample_facets : 1;
    for ( std::size_t f = 0; f < nf; f += stride )
        eval.push_back( f );
    s.evaluated = eval.size();
    // O(F) per facet (each sees every edge and facet): facets in parallel on the host threads, in
    // chunks so that a long evaluation reports its progress.
    const auto t0 = std::chrono::steady_clock::now();
    auto last = t0;
    const std::size_t chunk = std::max<std::size_t>( 1, eval.size() / 200 );
    for ( std::size_t begin = 0; begin < eval.size(); begin += chunk )
    {
        const std::size_t end = std::min( eval.size(), begin + chunk );
        Kokkos::parallel_for(
            "rubble::surface_slopes", Kokkos::RangePolicy<Kokkos::DefaultHostExecutionSpace>( begin, end ),
            [&]( std::size_t k )
            {
                const std::size_t f = eval[k];
                const auto& t = mesh.facets[f];
                const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
                const Vec3 n = ( 0.5 / s.area_m2[f] ) * cross( b - a, c - a );
                const Vec3& x = s.centroid[f];
                const Vec3 g = gravity.at( x ).acceleration + w * w * Vec3( x.x, x.y, 0.0 );
                const double gn = norm( g );
                s.slope_deg[f] = std::acos( std::clamp( -dot( n, g ) / gn, -1.0, 1.0 ) ) * 180.0 / units::pi;
                s.g_eff_m_s2[f] = gn;
            } );
        const auto now = std::chrono::steady_clock::now();
        if ( o.progress_interval_s > 0 &&
             std::chrono::duration<double>( now - last ).count() >= o.progress_interval_s && end < eval.size() )
        {
            last = now;
            const double elapsed = std::chrono::duration<double>( now - t0 ).count();
            std::fprintf( stderr, "slopes: %zu of %zu facets (%.0f%%)  elapsed %s  ETA %s\n", end, eval.size(),
                          100.0 * double( end ) / double( eval.size() ), Progress::formatDuration( elapsed ).c_str(),
                          Progress::formatDuration( elapsed * double( eval.size() - end ) / double( end ) ).c_str() );
        }
    }
    std::vector<std::size_t> order = eval;
    double total_area = 0;
    for ( std::size_t f : eval )
        total_area += s.area_m2[f];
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
    s.max_deg = order.empty() ? 0.0 : s.slope_deg[order.back()];
    return s;
}

std::vector<double> slopeHistogram( const SlopeMap& s, double bin_deg )
{
    const std::size_t nb = static_cast<std::size_t>( std::ceil( 180.0 / bin_deg ) );
    std::vector<double> h( nb, 0.0 );
    double total = 0;
    for ( std::size_t f = 0; f < s.slope_deg.size(); ++f )
        total += std::isfinite( s.slope_deg[f] ) ? s.area_m2[f] : 0.0;
    for ( std::size_t f = 0; f < s.slope_deg.size(); ++f )
        if ( std::isfinite( s.slope_deg[f] ) )
            h[std::min( nb - 1, static_cast<std::size_t>( s.slope_deg[f] / bin_deg ) )] += s.area_m2[f] / total;
    return h;
}
} // namespace rubble
