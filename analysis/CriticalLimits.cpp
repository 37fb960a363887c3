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

namespace
{
// The samples (t, y) whose y is finite.
void finiteSamples( const std::vector<double>& t, const std::vector<double>& y, std::vector<double>& tt,
                    std::vector<double>& yy )
{
    for ( std::size_t k = 0; k < t.size() && k < y.size(); ++k )
        if ( std::isfinite( y[k] ) )
        {
            tt.push_back( t[k] );
            yy.push_back( y[k] );
        }
}

// The means of two series of the same length.
void means( const std::vector<double>& a, const std::vector<double>& b, double& ma, double& mb )
{
    ma = mb = 0;
    const double n = static_cast<double>( a.size() );
    for ( std::size_t k = 0; k < a.size(); ++k )
    {
        ma += a[k] / n;
        mb += b[k] / n;
    }
}

// The block means of y over [t.front(), t.back()] in `blocks` equal-time blocks (empty blocks
// skipped; NaN samples skipped).
struct BlockMeans
{
    std::vector<double> t, y;
    double duration = 0;
};

BlockMeans blockMeans( const std::vector<double>& t, const std::vector<double>& y, int blocks )
{
    BlockMeans b;
    std::vector<double> tt, yy;
    finiteSamples( t, y, tt, yy );
    if ( tt.size() < 4 || blocks < 3 )
        return b;
    const double t0 = tt.front(), t1 = tt.back(), width = ( t1 - t0 ) / blocks;
    b.duration = t1 - t0;
    for ( int k = 0; k < blocks; ++k )
    {
        double st = 0, sy = 0;
        int n = 0;
        for ( std::size_t i = 0; i < tt.size(); ++i )
            if ( tt[i] >= t0 + k * width && ( tt[i] < t0 + ( k + 1 ) * width || ( k == blocks - 1 && tt[i] <= t1 ) ) )
            {
                st += tt[i];
                sy += yy[i];
                ++n;
            }
        if ( n > 0 )
        {
            b.t.push_back( st / n );
            b.y.push_back( sy / n );
        }
    }
    return b;
}

// Least-squares line through the points (bt, by): slope, its standard error from the residuals
// (m - 2 degrees of freedom), t, and the change over `duration`.
Trend fitTrend( const std::vector<double>& bt, const std::vector<double>& by, double duration, double floor )
{
    Trend tr;
    const int m = static_cast<int>( bt.size() );
    if ( m < 3 )
        return tr;
    double mt, my;
    means( bt, by, mt, my );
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
    tr.change = tr.slope * duration;
    tr.significant = std::abs( tr.t ) > tCritical99( m - 2 ) && std::abs( tr.change ) > floor;
    return tr;
}
} // namespace

Trend blockTrend( const std::vector<double>& t, const std::vector<double>& y, int blocks, double floor )
{
    const BlockMeans b = blockMeans( t, y, blocks );
    return fitTrend( b.t, b.y, b.duration, floor );
}

StepFit bestFall( const std::vector<double>& t, const std::vector<double>& y, int blocks, double floor )
{
    StepFit f;
    std::vector<double> tt, yy;
    finiteSamples( t, y, tt, yy );
    const int n = static_cast<int>( tt.size() );
    if ( n < 4 )
        return f;
    // y - mean = b u + s H_k (u = t - mean t, H_k = 1 from sample k on), for every k: the normal
    // equations from suffix sums, the residual sum of squares |y|^2 - c . X^T y; the smallest wins.
    double mt, my;
    means( tt, yy, mt, my );
    double suu = 0, suy = 0, syy = 0;
    for ( int i = 0; i < n; ++i )
    {
        const double u = tt[i] - mt, v = yy[i] - my;
        suu += u * u;
        suy += u * v;
        syy += v * v;
    }
    double best = INFINITY, hu = 0, hy = 0; // suffix sums of u and y - mean from sample k
    int best_k = -1;
    for ( int k = n - 1; k >= 1; --k )
    {
        hu += tt[k] - mt;
        hy += yy[k] - my;
        // H's column with its mean taken out: its square sums to sh, its products with u and y -
        // mean are hu and hy (those have mean zero).
        const double h = n - k, sh = h - h * h / n;
        const double det = suu * sh - hu * hu;
        if ( !( det > 1e-12 * suu * sh ) )
            continue;
        const double b = ( suy * sh - hu * hy ) / det, s = ( suu * hy - hu * suy ) / det;
        const double rss = syy - b * suy - s * hy;
        if ( s < 0 && rss < best )
        {
            best = rss;
            best_k = k;
            f.step = s;
        }
    }
    if ( best_k < 0 )
        return f;
    f.at_s = 0.5 * ( tt[best_k - 1] + tt[best_k] );
    for ( int i = best_k; i < n; ++i )
        yy[i] -= f.step;
    f.without = blockTrend( tt, yy, blocks, floor );
    return f;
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
    // A fall of the coordination number carried by one event is a rearrangement, not creep: contacts
    // open in batches (a grain settling into a new seat opens ~10-20 of a 2000-sphere pile's ~4000 at
    // once), and such a step in mid-hold reads as a significant trend. The fall counts as creep only
    // when the trend is still significant with the best-fitting single fall taken out (a rise taken out
    // instead would steepen the fall, not explain it).
    auto oneEvent = [&]( const Trend& tr, const std::vector<double>& tt, const std::vector<double>& yy, double floor,
                         StepFit& event )
    {
        if ( !( tr.significant && tr.slope < 0 ) )
            return false;
        event = bestFall( tt, yy, o.blocks, floor );
        return !( event.without.significant && event.without.slope < 0 );
    };
    if ( o.coordination_events )
        v.coordination_one_event = oneEvent( v.coordination, tc, yc, o.coordination_floor, v.coordination_event );
    if ( o.eta_events )
        v.eta_one_event = oneEvent( v.eta_b, tb, yb, o.eta_floor, v.eta_event );
    char buf[400];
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
    flag( v.eta_b, v.eta_b.slope < 0 && !v.eta_one_event, "eta_B", "" );
    flag( v.coordination, v.coordination.slope < 0 && !v.coordination_one_event, "coordination number", "" );
    if ( !v.creeping )
    {
        v.reason = "no significant trend of theta_max, eta_B or the coordination number in a failure direction";
        // What was discounted: "(<name> fell by .., but by a step of .. at .. s of the hold: <what>; ...)".
        auto discounted = [&]( const char* name, const Trend& tr, const StepFit& e, const char* what )
        {
            std::snprintf( buf, sizeof buf,
                           " (%s fell by %.4g, t = %.3g, but by a step of %+.4g at %.0f s of the hold: %s; without "
                           "the step %+.4g, t = %.3g)",
                           name, tr.change, tr.t, e.step, e.at_s, what, e.without.change, e.without.t );
            v.reason += buf;
        };
        if ( v.coordination_one_event )
            discounted( "the coordination number", v.coordination, v.coordination_event, "one rearrangement" );
        if ( v.eta_one_event )
            discounted( "eta_B", v.eta_b, v.eta_event, "one event" );
    }
    return v;
}

double liftOffTime( const std::vector<double>& t, const std::vector<double>& farthest_m, double fraction )
{
    const std::size_t n = std::min( t.size(), farthest_m.size() );
    if ( n == 0 || !std::isfinite( farthest_m[0] ) )
        return NAN;
    for ( std::size_t k = 1; k < n; ++k )
        if ( farthest_m[k] > farthest_m[0] * ( 1.0 + fraction ) )
            return t[k] - t[0];
    return NAN;
}

std::string creepTrendsCsvHeader()
{
    return "theta_max_change_deg,theta_max_t,eta_b_change,eta_b_t,coordination_change,coordination_t";
}

std::string creepTrendsCsv( const CreepVerdict& v )
{
    char buf[200];
    std::snprintf( buf, sizeof buf, "%.4g,%.3g,%.4g,%.3g,%.4g,%.3g", v.theta_max.change, v.theta_max.t, v.eta_b.change,
                   v.eta_b.t, v.coordination.change, v.coordination.t );
    return buf;
}

std::string creepTrendsText( const CreepVerdict& v, const CreepTestOptions& o )
{
    char buf[300];
    std::snprintf( buf, sizeof buf,
                   "theta_max %+.3g deg (t %.3g; floor %g), eta_B %+.3g (t %.3g; floor %g), coordination number "
                   "%+.3g (t %.3g; floor %g)",
                   v.theta_max.change, v.theta_max.t, o.theta_floor_deg, v.eta_b.change, v.eta_b.t, o.eta_floor,
                   v.coordination.change, v.coordination.t, o.coordination_floor );
    return buf;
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
