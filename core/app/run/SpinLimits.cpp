#include "SpinLimits.hpp"
#include "SpinParams.hpp"

#include "analysis/CriticalLimits.hpp"
#include "core/Hdf5File.hpp"

#include <cmath>
#include <cstdio>

namespace rubble
{
SpinLimits findSpinLimits( const std::vector<double>& t, const std::vector<double>& period_h,
                           const std::vector<double>& ba, const std::vector<double>& ca, const std::vector<double>& eta,
                           double t_reference, double axis_tol, double packing_tol )
{
    SpinLimits out;
    std::size_t k0 = 0;
    while ( k0 + 1 < t.size() && t[k0] < t_reference - 1e-9 )
        ++k0;
    if ( t.empty() )
        return out;
    out.reference_time_s = t[k0];
    // The packing reference: the first measured eta_B at or after the reference time (analysis
    // passes may be sparser than the rows).
    std::size_t e0 = k0;
    while ( e0 + 1 < t.size() && !std::isfinite( eta[e0] ) )
        ++e0;
    auto mark = [&]( SpinLimit& l, std::size_t k, const char* q, double v, double ref )
    {
        l.reached = true;
        l.time_s = t[k];
        l.period_h = period_h[k];
        l.quantity = q;
        l.value = v;
        l.reference = ref;
    };
    for ( std::size_t k = k0; k < t.size(); ++k )
    {
        if ( !out.c1.reached )
        {
            if ( std::abs( ba[k] - ba[k0] ) > axis_tol )
                mark( out.c1, k, "b_over_a", ba[k], ba[k0] );
            else if ( std::abs( ca[k] - ca[k0] ) > axis_tol )
                mark( out.c1, k, "c_over_a", ca[k], ca[k0] );
        }
        if ( !out.c2.reached && k >= e0 && std::isfinite( eta[e0] ) && std::isfinite( eta[k] ) &&
             std::abs( eta[k] - eta[e0] ) > packing_tol )
            mark( out.c2, k, "eta_b", eta[k], eta[e0] );
    }
    return out;
}

HoldCreep holdCreepTest( const std::string& file, double hold, const CreepTestOptions& options )
{
    Hdf5File f( file, Hdf5File::Mode::Read );
    auto col = [&]( const char* name ) { return f.readDataset<double>( std::string( "/diagnostics/" ) + name ); };
    const auto t = col( "time_s" ), th = col( "theta_max_deg" ), eta = col( "eta_b" ),
               cn = col( "coordination_number" ), T = col( "spin_period_target_h" ), dis = col( "disrupted" );
    std::vector<double> ht, hth, heta, hcn;
    std::vector<std::size_t> rows; // the hold's rows
    HoldCreep h;
    for ( std::size_t k = 0; k < t.size(); ++k )
        if ( t[k] >= hold - 1e-9 )
        {
            rows.push_back( k );
            ht.push_back( t[k] - hold );
            hth.push_back( th[k] );
            heta.push_back( eta[k] );
            hcn.push_back( cn[k] );
            h.period_h = T[k];
            h.disrupted = h.disrupted || dis[k] > 0.5;
        }
    h.duration_s = ht.empty() ? 0.0 : ht.back();
    h.verdict = creepTest( ht, hth, heta, hcn, options );
    if ( f.exists( "/diagnostics/max_distance_m" ) )
    {
        const auto far = col( "max_distance_m" );
        std::vector<double> hfar;
        for ( std::size_t k : rows )
            if ( k < far.size() )
                hfar.push_back( far[k] );
        h.lift_off_s = liftOffTime( ht, hfar );
    }
    return h;
}

std::string spinLimitsReport( const std::string& file, const Config& config )
{
    Hdf5File f( file, Hdf5File::Mode::Read );
    auto col = [&]( const char* name ) { return f.readDataset<double>( std::string( "/diagnostics/" ) + name ); };
    const SpinLimits l =
        findSpinLimits( col( "time_s" ), col( "spin_period_target_h" ), col( "b_over_a" ), col( "c_over_a" ),
                        col( "eta_b" ), SpinParams::fromConfig( config ).time_start_s );
    std::string out;
    char buf[300];
    auto line = [&]( const char* name, const SpinLimit& s, const char* what )
    {
        if ( s.reached )
            std::snprintf( buf, sizeof buf, "  %s = %.4f h at t = %.6g s (%s %.5f -> %.5f)\n", name, s.period_h,
                           s.time_s, s.quantity.c_str(), s.reference, s.value );
        else
            std::snprintf( buf, sizeof buf, "  %s not reached (%s)\n", name, what );
        out += buf;
    };
    out += "critical spin limits (reference at t = " + std::to_string( l.reference_time_s ) + " s):\n";
    line( "T_c1", l.c1, "|d(b/a)|, |d(c/a)| <= 0.01" );
    line( "T_c2", l.c2, "|d eta_B| <= 0.001" );
    const double hold = SpinParams::fromConfig( config ).hold_from_s;
    if ( hold >= 0 )
    {
        const HoldCreep h = holdCreepTest( file, hold );
        std::snprintf( buf, sizeof buf, "creep test over the hold at T = %.4f h (%.6g s, last 2/3): %s: ", h.period_h,
                       h.duration_s, h.verdict.creeping ? "CREEPING" : "stable" );
        out += buf + h.verdict.reason + "\n  trends over the analysed hold: " + creepTrendsText( h.verdict ) + "\n";
        if ( std::isfinite( h.lift_off_s ) )
        {
            std::snprintf( buf, sizeof buf,
                           "  surface lift-off at %.6g s of the hold (the farthest sphere %g%% farther out than at its "
                           "start)\n",
                           h.lift_off_s, 100 * kLiftOffFraction );
            out += buf;
        }
    }
    return out;
}
} // namespace rubble
