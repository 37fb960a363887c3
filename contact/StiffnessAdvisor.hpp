#pragma once
// Proposes the normal stiffness k_N and the time step for a body (SPEC "Stiffness and time step"):
// the largest overlap should stay below a fraction f (1%) of the smallest radius.
//
//  static load: the pressure at the centre of the settled body, P_c = (2 pi / 3) G rho^2 R^2 (the
//    polar column of a uniform sphere; spin only lowers equatorial loads), plus rho |g| 2R for an
//    external field, times a dynamic load factor (1 + Gamma when the container shakes with peak
//    acceleration Gamma g), carried by a contact of the largest spheres: F = P_c (2 r_max)^2, and
//    k_N >= F / (f r_min);
//  impact load (optional): a head-on impact at speed v between the lightest spheres,
//    k_N >= mu_min v^2 / (f r_min)^2 (the peak overlap of an undamped linear spring is v sqrt(mu/k));
//  time step: dt = t_coll / steps_per_collision with t_coll = pi sqrt(mu_min / k_N).
#include <string>

namespace rubble
{
struct StiffnessInput
{
    double r_min = 0, r_max = 0;    // m
    double mu_min = 0;              // smallest reduced mass, kg (m_min / 2 for equal spheres)
    double body_mass = 0;           // kg
    double body_radius = 0;         // m (settled body)
    double external_g = 0;          // |g| of a uniform field, m/s^2
    double impact_speed = 0;        // m/s; 0 = static load only
    double load_factor = 1;         // multiplies the static load (e.g. 1 + Gamma under shaking)
    double overlap_fraction = 0.01; // target largest overlap / r_min
    double steps_per_collision = 40;
};

struct StiffnessProposal
{
    double k_n = 0;    // N/m
    double t_coll = 0; // s
    double dt = 0;     // s
    double static_k = 0, impact_k = 0;
    double central_pressure = 0; // Pa
    std::string reason;          // one paragraph for the run log
};

StiffnessProposal proposeStiffness( const StiffnessInput& in );
} // namespace rubble
