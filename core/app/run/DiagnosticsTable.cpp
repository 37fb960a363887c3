#include "DiagnosticsTable.hpp"

#include "SpinController.hpp"

#include "contact/ContactSolver.hpp"

#include <cmath>

namespace rubble
{
const std::vector<DiagnosticsColumn>& diagnosticsTable()
{
    using D = DiagnosticsInput;
    static const std::vector<DiagnosticsColumn> table{
        { "time_s", "s", "simulated time", []( const D& d ) { return d.time_s; } },
        { "step", "", "step number", []( const D& d ) { return double( d.step ); } },
        { "total_mass_kg", "kg", "total mass of the particles", []( const D& d ) { return d.moments.mass; } },
        { "kinetic_energy_J", "J", "translational kinetic energy", []( const D& d ) { return d.moments.ke_trans; } },
        { "rotational_energy_J", "J", "rotational kinetic energy of the spheres",
          []( const D& d ) { return d.moments.ke_rot; } },
        { "potential_energy_J", "J", "gravitational potential energy",
          []( const D& d ) { return d.potential_energy_J; } },
        { "total_energy_J", "J", "kinetic + rotational + potential",
          []( const D& d ) { return d.moments.kineticEnergy() + d.potential_energy_J; } },
        { "momentum_x_kg_m_s", "kg m/s", "total linear momentum, x",
          []( const D& d ) { return d.moments.momentum().x; } },
        { "momentum_y_kg_m_s", "kg m/s", "total linear momentum, y",
          []( const D& d ) { return d.moments.momentum().y; } },
        { "momentum_z_kg_m_s", "kg m/s", "total linear momentum, z",
          []( const D& d ) { return d.moments.momentum().z; } },
        { "angular_momentum_x_kg_m2_s", "kg m^2/s", "total angular momentum about the origin, x",
          []( const D& d ) { return d.moments.angularMomentum().x; } },
        { "angular_momentum_y_kg_m2_s", "kg m^2/s", "total angular momentum about the origin, y",
          []( const D& d ) { return d.moments.angularMomentum().y; } },
        { "angular_momentum_z_kg_m2_s", "kg m^2/s", "total angular momentum about the origin, z",
          []( const D& d ) { return d.moments.angularMomentum().z; } },
        { "a_m", "m", "largest extent along the principal axes", []( const D& d ) { return d.axes.extent[0]; } },
        { "b_m", "m", "intermediate extent", []( const D& d ) { return d.axes.extent[1]; } },
        { "c_m", "m", "smallest extent", []( const D& d ) { return d.axes.extent[2]; } },
        { "b_over_a", "", "axis ratio b/a", []( const D& d ) { return d.axes.ratioBA(); } },
        { "c_over_a", "", "axis ratio c/a", []( const D& d ) { return d.axes.ratioCA(); } },
        { "max_distance_m", "m", "largest distance of a particle from the centre of mass",
          []( const D& d ) { return d.max_distance_m; } },
        { "pair_contacts", "", "touching particle pairs",
          []( const D& d ) { return double( d.contacts ? d.contacts->pair_contacts : 0 ); } },
        { "wall_contacts", "", "touching particle-wall pairs",
          []( const D& d ) { return double( d.contacts ? d.contacts->wall_contacts : 0 ); } },
        { "coordination_number", "", "mean number of particle contacts per particle (2 pairs / N)",
          []( const D& d )
          { return d.contacts ? 2.0 * double( d.contacts->pair_contacts ) / double( d.n_particles ) : 0.0; } },
        { "max_overlap_over_rmin", "", "largest overlap divided by the smallest radius",
          []( const D& d ) { return d.contacts ? d.contacts->max_overlap / d.r_min_m : 0.0; } },
        // Spin-up (spin.enabled; NaN otherwise).
        { "spin_period_target_h", "h", "period prescribed by the spin path",
          []( const D& d ) { return d.spin ? d.spin->targetPeriodHours( d.time_s ) : NAN; } },
        { "spin_period_h", "h", "measured spin period of the main body about its largest-moment axis",
          []( const D& d ) { return d.spin ? d.spin->measuredPeriodHours() : NAN; } },
        { "main_body_particles", "", "particles of the main body (not shed)",
          []( const D& d ) { return d.spin ? double( d.spin->mainBodyParticles() ) : NAN; } },
        { "disrupted", "", "1 once global disruption has been detected (the spin is no longer held)",
          []( const D& d ) { return d.spin ? double( d.spin->disrupted() ) : NAN; } },
        // Granular analysis (analysis.enabled; Eqs. 13-21; NaN in rows without an analysis pass).
        { "eta_b", "", "internal packing fraction: mean Voronoi packing of internal particles (Eq. 14)",
          []( const D& d ) { return d.granular.eta_b; } },
        { "internal_particles", "", "particles deeper than analysis.internal_depth_m below the surface",
          []( const D& d ) { return d.granular.internal; } },
        { "zero_contact_fraction", "", "fraction of main-body particles with no contact",
          []( const D& d ) { return d.granular.zero_contact_fraction; } },
        { "one_contact_fraction", "", "fraction of main-body particles with one contact",
          []( const D& d ) { return d.granular.one_contact_fraction; } },
        { "s_max_Pa", "Pa", "largest RVE shear stress s = (s1 - s3)/2", []( const D& d ) { return d.granular.s_max; } },
        { "p_max_Pa", "Pa", "most compressive RVE mean stress p = (s1 + s2 + s3)/3 (Eq. 21b; compression negative)",
          []( const D& d ) { return d.granular.p_max; } },
        { "theta_max_deg", "deg", "largest mobilized friction angle asin(s/p) over the RVEs (Eq. 20)",
          []( const D& d ) { return d.granular.theta_max_deg; } },
        { "antisymmetry_max", "", "largest |antisymmetric| / |symmetric| part of an RVE stress",
          []( const D& d ) { return d.granular.antisymmetry_max; } },
        { "rve_s_max", "", "index of the RVE with s_max", []( const D& d ) { return d.granular.rve_s_max; } },
        { "rve_p_max", "", "index of the RVE with p_max", []( const D& d ) { return d.granular.rve_p_max; } },
        { "rve_theta_max", "", "index of the RVE with theta_max",
          []( const D& d ) { return d.granular.rve_theta_max; } },
        { "rves", "", "number of RVEs", []( const D& d ) { return d.granular.rves; } },
        { "voronoi_wall_s", "s", "wall time of the Voronoi tessellation of this row",
          []( const D& d ) { return d.granular.voronoi_s; } },
        { "analysis_wall_s", "s", "wall time of the whole analysis pass of this row",
          []( const D& d ) { return d.granular.pass_s; } },
    };
    return table;
}

std::vector<TimeSeriesColumn> diagnosticColumns()
{
    std::vector<TimeSeriesColumn> out;
    for ( const auto& c : diagnosticsTable() )
        out.push_back( { c.name, c.unit, c.doc } );
    return out;
}

std::vector<double> diagnosticsRow( const DiagnosticsInput& d )
{
    std::vector<double> out;
    out.reserve( diagnosticsTable().size() );
    for ( const auto& c : diagnosticsTable() )
        out.push_back( c.value( d ) );
    return out;
}
} // namespace rubble
