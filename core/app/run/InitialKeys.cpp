// The keys of the initial state (read by InitialConditions).
#include "RunConfigSections.hpp"
#include "RunParams.hpp"

#include "core/ConfigKeys.hpp"

namespace rubble
{
using namespace config_keys;

// [initial]: initial conditions.
std::vector<ConfigKey> initialConfigKeys()
{
    return {
        stringKey( "initial.kind", "cloud",
                   "Initial condition: 'cloud' = uniform random cloud of equal spheres at rest; 'file' = particles "
                   "of an HDF5 snapshot or pile (initial.file); 'build' = build the pile of the [build] keys first "
                   "(reused when build.output already holds a pile built from the same keys).",
                   { "cloud", "file", "build" } ),
        stringKey( "initial.file", "", "HDF5 snapshot to start from when initial.kind = 'file'." ),
        intKey( "initial.n_particles", 2000, "Number of spheres in the cloud.", 1, 1e9 ),
        floatKey( "initial.particle_radius_m", 10.0, "m", "Radius of each sphere of the cloud.", 0.0, inf, true ),
        floatKey( "initial.cloud_radius_m", 600.0, "m", "Radius of the spherical cloud (centres inside it).", 0.0, inf,
                  true ),
        floatKey( "initial.total_mass_kg", 5.23e11, "kg",
                  "Total mass of the cloud, shared equally (default: Didymos primary, M_P of the paper).", 0.0, inf,
                  true ),
        floatKey( "initial.spin_period_h", 0.0, "h", "Initial rigid rotation of the cloud about +z (0 = none).", 0.0,
                  inf ),
        floatKey( "initial.bulk_density_kg_m3", 0.0, "kg m^-3",
                  "Bulk density the pile of initial.file / build.output is given by scaling every grain's mass and "
                  "moment of inertia by rho / rho_file (shape and arrangement fixed: the paper's rho_B = 2100 M_a/M_P "
                  "of Table 4, one pile for all densities). 0 = the file's masses. Needs a pile that records "
                  "/pile bulk_density_kg_m3 (rubble build writes it).",
                  0.0, inf ) };
}

InitialParams InitialParams::fromConfig( const Config& c )
{
    InitialParams p;
    p.kind = c.getString( "initial.kind" );
    p.file = c.getString( "initial.file" );
    p.n_particles = static_cast<std::size_t>( c.getInt( "initial.n_particles" ) );
    p.particle_radius_m = c.getFloat( "initial.particle_radius_m" );
    p.cloud_radius_m = c.getFloat( "initial.cloud_radius_m" );
    p.total_mass_kg = c.getFloat( "initial.total_mass_kg" );
    p.spin_period_h = c.getFloat( "initial.spin_period_h" );
    p.bulk_density_kg_m3 = c.getFloat( "initial.bulk_density_kg_m3" );
    p.pile_file = p.kind == "build" ? c.getString( "build.output" ) : p.kind == "file" ? p.file : std::string();
    return p;
}
} // namespace rubble
