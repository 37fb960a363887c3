#include "CriticalLimits.hpp"

#include "core/Units.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace rubble
{
namespace
{
// Two-sided 1% critical values of Student's t for 1..30 degrees of freedom.
double tCritical99( int dof )
{
    static const double t[30] = { 63.657, 9.925, 5.841, 4.604, 4.032, 3.707, 3.499, 3.355, 3.250, 3.169,
                                  3.106,  3.055, 3.012, 2.977, 2.947, 2.921, 2.898, 2.878, 2.861, 2.845,
                                  2.831,  2.819, 2.807, 2.797, 2.787, 2.779, 2.771, 2.763, 2.756, 2.750 };
    return dof < 1 ? INFINITY : ( dof <= 30 ? t[dof - 1] : 2.576 );
}
} // namespace

Trend blockTrend( const std::vector<double>& t, const std::vector<double>& y, int blocks, double floor )
{
    Trend tr;
    std::vector<double> tt, yy;
    for ( std::size_t k = 0; k < t.size() && k < y.size(); ++k )
        if ( std::isfinite( y[k] ) )
        {
            tt.push_back( t[k] );
            yy.push_back( y[k] );
        }
    if ( tt.size() < 4 || blocks < 3 )
        return tr;
    const double t0 = tt.front(), t1 = tt.back(), width = ( t1 - t0 ) / blocks;
    std::vector<double> bt, by;
    for ( int b = 0; b < blocks; ++b )
    {
        double st = 0, sy = 0;
        int n = 0;
        for ( std::size_t k = 0; k < tt.size(); ++k )
            if ( tt[k] >= t0 + b * width && ( tt[k] < t0 + ( b + 1 ) * width || ( b == blocks - 1 && tt[k] <= t1 ) ) )
            {
                st += tt[k];
                sy += yy[k];
                ++n;
            }
        if ( n > 0 )
        {
            bt.push_back( st / n );
            by.push_back( sy / n );
        }
    }
    const int m = static_cast<int>( bt.size() );
    if ( m < 3 )
        return tr;
    double mt = 0, my = 0;
    for ( int b = 0; b < m; ++b )
    {
        mt += bt[b] / m;
        my += by[b] / m;
    }
    double sxx = 0, sxy = 0;
    for ( int b = 0; b < m; ++b )
    {
        sxx += ( bt[b] - mt ) * ( bt[b] - mt );
        sxy += ( bt[b] - mt ) * ( by[b] - my );
    }
    tr.slope = sxy / sxx;
    double rss = 0;
    for ( int b = 0; b < m; ++b )
    {
        const double r = by[b] - my - tr.slope * ( bt[b] - mt );
        rss += r * r;
    }
    tr.stderr_slope = std::sqrt( rss / ( m - 2 ) / sxx );
    tr.t = tr.stderr_slope > 0 ? tr.slope / tr.stderr_slope : ( tr.slope != 0 ? INFINITY : 0.0 );
    if ( tr.slope < 0 && std::isinf( tr.t ) )
        tr.t = -INFINITY;
    tr.change = tr.slope * ( t1 - t0 );
    tr.significant = std::abs( tr.t ) > tCritical99( m - 2 ) && std::abs( tr.change ) > floor;
    return tr;
}

CreepVerdict creepTest( const std::vector<double>& t, const std::vector<double>& theta, const std::vector<double>& eta,
                        const std::vector<double>& cn, const CreepTestOptions& o )
{
    CreepVerdict v;
    if ( t.empty() )
        return v;
    const double start = t.front() + o.skip_fraction * ( t.back() - t.front() );
    auto tail = [&]( const std::vector<double>& y, std::vector<double>& tt, std::vector<double>& yy )
    {
        for ( std::size_t k = 0; k < t.size() && k < y.size(); ++k )
            if ( t[k] >= start )
            {
                tt.push_back( t[k] );
                yy.push_back( y[k] );
            }
    };
    std::vector<double> ta, ya, tb, yb, tc, yc;
    tail( theta, ta, ya );
    tail( eta, tb, yb );
    tail( cn, tc, yc );
    v.theta_max = blockTrend( ta, ya, o.blocks, o.theta_floor_deg );
    v.eta_b = blockTrend( tb, yb, o.blocks, o.eta_floor );
    v.coordination = blockTrend( tc, yc, o.blocks, o.coordination_floor );
    char buf[200];
    auto flag = [&]( const Trend& tr, bool failure_direction, const char* name, const char* unit )
    {
        if ( v.creeping || !tr.significant || !failure_direction )
            return;
        v.creeping = true;
        std::snprintf( buf, sizeof buf, "%s changed by %+.4g%s over the analysed hold (t = %.3g)", name, tr.change,
                       unit, tr.t );
        v.reason = buf;
    };
    flag( v.theta_max, v.theta_max.slope > 0, "theta_max", " deg" );
    flag( v.eta_b, v.eta_b.slope < 0, "eta_B", "" );
    flag( v.coordination, v.coordination.slope < 0, "coordination number", "" );
    if ( !v.creeping )
        v.reason = "no significant trend of theta_max, eta_B or the coordination number in a failure direction";
    return v;
}

KappaFit fitKappa( const std::vector<double>& rho, const std::vector<double>& omega, double period_h )
{
    KappaFit f;
    f.period_h = period_h;
    double sxx = 0, sxy = 0;
    for ( std::size_t k = 0; k < rho.size(); ++k )
    {
        const double x = std::sqrt( 4.0 * units::pi * units::G * rho[k] / 3.0 );
        sxx += x * x;
        sxy += x * omega[k];
    }
    if ( !( sxx > 0 ) )
        return f;
    f.kappa = sxy / sxx;
    double rss = 0;
    for ( std::size_t k = 0; k < rho.size(); ++k )
    {
        const double r = omega[k] - f.kappa * std::sqrt( 4.0 * units::pi * units::G * rho[k] / 3.0 );
        rss += r * r;
    }
    f.stderr_kappa = rho.size() > 1 ? std::sqrt( rss / double( rho.size() - 1 ) / sxx ) : 0.0;
    // Omega(T) = kappa sqrt(4 pi G rho_c / 3)  ->  rho_c = 3 Omega^2 / (4 pi G kappa^2).
    const double w = 2.0 * units::pi / ( period_h * units::hour_s );
    f.critical_density = 3.0 * w * w / ( 4.0 * units::pi * units::G * f.kappa * f.kappa );
    return f;
}
} // namespace rubble
