// The keys of the rubble-pile builder (read by PileBuilder and RandomPacking).
#include "BuildKeys.hpp"
#include "BuildParams.hpp"

#include "core/ConfigKeys.hpp"

namespace rubble
{
using namespace config_keys;

// [build]: rubble-pile models (docs/builder.md).
std::vector<ConfigKey> buildConfigKeys()
{
    return {
        stringKey( "build.name", "RCP", "Name of the configuration (a Table 2 label: HCP, RCP, RCPC, PP1, PP2, PPC)." ),
        stringKey( "build.shape_file", "",
                   "Shape model to carve: Wavefront .obj, or the vertex .csv of a vertex/facet CSV pair. Empty = "
                   "the embedded Didymos-like shape (docs/builder.md)." ),
        stringKey( "build.shape_facets_file", "",
                   "Facet CSV of a vertex/facet pair (empty = found beside the vertex file)." ),
        stringKey( "build.shape_units", "auto",
                   "Length unit of the shape file: m, km, or auto (km if the largest "
                   "extent is below 100).",
                   { "m", "km", "auto" } ),
        stringKey( "build.packing", "random",
                   "'hcp' = hexagonal close packing built directly; 'random' = the paper's collapse, shake and settle "
                   "procedure.",
                   { "hcp", "random" } ),
        floatKey( "build.radius_min_m", 10.0, "m",
                  "Smallest particle radius (equal to build.radius_max_m: "
                  "monodisperse).",
                  0.0, inf, true ),
        floatKey( "build.radius_max_m", 10.0, "m", "Largest particle radius.", 0.0, inf, true ),
        floatKey( "build.size_exponent", -3.0, "", "Exponent q of the differential size distribution dN/dr ~ r^q.",
                  -10.0, 10.0 ),
        intKey( "build.max_particles", 10000000,
                "Refuse a build whose estimated sphere count (before placing any) is above this (0 = no bound): "
                "the usual cause is build.shape_units (a model in metres read as km has 1e9 times the volume).",
                0, 9.2e18 ),
        intKey( "build.target_particles", 0,
                "Resolution knob: scale all radii so that the carved model has about this many particles (0 = use "
                "the radii as given).",
                0, 1e9 ),
        floatKey( "build.bulk_density_kg_m3", 2100.0, "kg m^-3",
                  "Bulk density rho_B = M_a / V_shape that the grain masses are scaled to.", 0.0, inf, true ),
        stringKey( "build.core", "none",
                   "Core variant: 'none'; 'hcp' = an HCP core of build.core_radius_m inside the random packing "
                   "(RCPC); 'dense' = grains with centres within build.core_radius_m are build.core_density_ratio "
                   "times denser (PPC).",
                   { "none", "hcp", "dense" } ),
        floatKey( "build.core_radius_m", 200.0, "m", "Radius of the core (build.core = hcp or dense).", 0.0, inf,
                  true ),
        floatKey( "build.core_density_ratio", 1.5, "", "Grain density of the core over that of the shell (dense core).",
                  0.0, inf, true ),
        floatKey( "build.carve_depth_radii", 0.5, "",
                  "Carving keeps a sphere when its centre lies inside the shape at least this many of its own radii "
                  "deep (0 = centre inside). 0.5 reproduces the particle counts of Table 2 for both HCP and RCP "
                  "(docs/builder.md).",
                  -1e3, 1e3 ),
        floatKey( "build.hcp_gap_fraction", 0.0, "",
                  "HCP nearest-neighbour distance is 2 r (1 + gap): 0 = touching spheres.", 0.0, 1.0 ),
        floatKey( "build.pile_margin_m", 0.0, "m",
                  "The random pile is built with a radius of the shape's circumscribed radius plus this plus "
                  "r_max (0 = 5% of the circumscribed radius).",
                  0.0, inf ),
        floatKey( "build.cloud_fill", 0.25, "", "Solid fraction of the initial random cloud.", 0.01, 0.3 ),
        floatKey( "build.eps", 0.2, "", "Coefficient of restitution of the packing runs (frictionless).", 0.0, 1.0,
                  true ),
        floatKey( "build.steps_per_collision", 20.0, "", "Time-step resolution of the packing runs.", 5.0, 1e6 ),
        floatKey( "build.collapse_time_s", 0.0, "s", "Duration of the collapse (0 = 1.2 free-fall times of the cloud).",
                  0.0, inf ),
        floatKey( "build.shake_gravity_m_s2", 9.80665, "m/s^2", "Uniform field during shaking (the paper: 1 g).", 0.0,
                  inf, true ),
        floatKey( "build.shake_gamma", 0.8, "",
                  "Peak acceleration of the oscillating shell over the field (below 1: the pile never lifts off).", 0.0,
                  1e3, true ),
        floatKey( "build.shake_frequency_hz", 1.0, "Hz", "Frequency of the shell's oscillation.", 0.0, 1e6, true ),
        floatKey( "build.shake_cycles", 10.0, "", "Number of oscillations.", 0.0, 1e6 ),
        floatKey( "build.shake_ramp_s", 10.0, "s",
                  "The shaking field is switched on over this time before the oscillations are counted.", 0.0, inf ),
        floatKey( "build.settle_time_s", 0.0, "s",
                  "Duration of settling under self-gravity (0 = 3 free-fall times of the pile).", 0.0, inf ),
        stringKey( "build.work_dir", "build-work",
                   "Folder for the packing runs (one per step; a killed build resumes from it)." ),
        stringKey( "build.output", "pile.h5", "The rubble-pile model (HDF5 snapshot that runs start from)." ) };
}

BuildParams BuildParams::fromConfig( const Config& c )
{
    BuildParams b;
    b.source = c.sourceName();
    b.name = c.getString( "build.name" );
    b.shape_file = c.getString( "build.shape_file" );
    b.shape_facets_file = c.getString( "build.shape_facets_file" );
    b.shape_units = c.getString( "build.shape_units" );
    b.packing = c.getString( "build.packing" );
    b.core = c.getString( "build.core" );
    b.work_dir = c.getString( "build.work_dir" );
    b.output = c.getString( "build.output" );
    b.radius_min_m = c.getFloat( "build.radius_min_m" );
    b.radius_max_m = c.getFloat( "build.radius_max_m" );
    b.size_exponent = c.getFloat( "build.size_exponent" );
    b.max_particles = c.getInt( "build.max_particles" );
    b.target_particles = c.getInt( "build.target_particles" );
    b.core_radius_m = c.getFloat( "build.core_radius_m" );
    b.core_density_ratio = c.getFloat( "build.core_density_ratio" );
    b.carve_depth_radii = c.getFloat( "build.carve_depth_radii" );
    b.hcp_gap_fraction = c.getFloat( "build.hcp_gap_fraction" );
    b.bulk_density_kg_m3 = c.getFloat( "build.bulk_density_kg_m3" );
    b.pile_margin_m = c.getFloat( "build.pile_margin_m" );
    b.cloud_fill = c.getFloat( "build.cloud_fill" );
    b.eps = c.getFloat( "build.eps" );
    b.steps_per_collision = c.getFloat( "build.steps_per_collision" );
    b.collapse_time_s = c.getFloat( "build.collapse_time_s" );
    b.shake_gravity_m_s2 = c.getFloat( "build.shake_gravity_m_s2" );
    b.shake_gamma = c.getFloat( "build.shake_gamma" );
    b.shake_frequency_hz = c.getFloat( "build.shake_frequency_hz" );
    b.shake_cycles = c.getFloat( "build.shake_cycles" );
    b.shake_ramp_s = c.getFloat( "build.shake_ramp_s" );
    b.settle_time_s = c.getFloat( "build.settle_time_s" );
    return b;
}
} // namespace rubble
