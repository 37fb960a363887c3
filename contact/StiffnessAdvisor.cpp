#include "StiffnessAdvisor.hpp"

#include "core/Units.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace rubble
{
StiffnessProposal proposeStiffness( const StiffnessInput& in )
{
    if ( !( in.r_min > 0 ) || !( in.r_max >= in.r_min ) || !( in.mu_min > 0 ) || !( in.overlap_fraction > 0 ) ||
         !( in.steps_per_collision > 0 ) )
        throw std::invalid_argument( "proposeStiffness: radii, masses, overlap fraction and steps must be positive" );
    StiffnessProposal p;
    const double big_r = std::max( in.body_radius, in.r_max );
    const double rho = in.body_mass / ( 4.0 / 3.0 * units::pi * big_r * big_r * big_r );
    p.central_pressure = in.load_factor * ( 2.0 * units::pi / 3.0 * units::G * rho * rho * big_r * big_r +
                                            rho * in.external_g * 2.0 * big_r );
    const double allowed = in.overlap_fraction * in.r_min;
    p.static_k = p.central_pressure * 4.0 * in.r_max * in.r_max / allowed;
    p.impact_k = in.impact_speed > 0 ? in.mu_min * in.impact_speed * in.impact_speed / ( allowed * allowed ) : 0.0;
    p.k_n = std::max( p.static_k, p.impact_k );
    p.t_coll = units::pi * std::sqrt( in.mu_min / p.k_n );
    p.dt = p.t_coll / in.steps_per_collision;
    char impact[160] = "no impact load (contact.stiffness_load = \"static\")";
    if ( in.impact_speed > 0 )
        std::snprintf( impact, sizeof impact, "impacts at %.4g m/s need k_N >= %.4g N/m", in.impact_speed, p.impact_k );
    char buf[800];
    std::snprintf( buf, sizeof buf,
                   "k_N = %.4g N/m from the %s load: central pressure %.4g Pa (bulk density %.4g kg/m^3, radius "
                   "%.4g m%s, load factor %.3g) on spheres of r_max = %.4g m gives k_N >= %.4g N/m; %s. Largest "
                   "overlap target %.3g%% "
                   "of r_min = %.4g m. Collision time pi sqrt(mu_min/k_N) = %.4g s, dt = t_coll/%.0f = %.4g s.",
                   p.k_n, p.impact_k > p.static_k ? "impact" : "static", p.central_pressure, rho, big_r,
                   in.external_g > 0 ? ", plus the external field" : "", in.load_factor, in.r_max, p.static_k, impact,
                   100.0 * in.overlap_fraction, in.r_min, p.t_coll, in.steps_per_collision, p.dt );
    p.reason = buf;
    return p;
}
} // namespace rubble
