// The schema: every configuration key rubble accepts, with unit, default and accepted range.
// docs/config.md is generated from this table (`rubble config --markdown`; a test keeps it in sync).
#include "Config.hpp"

#include <limits>

namespace rubble
{
namespace
{
constexpr double inf = std::numeric_limits<double>::infinity();

ConfigKey floatKey( std::string name, double def, std::string unit, std::string doc, double lo, double hi,
                    bool lo_exclusive = false )
{
    ConfigKey k;
    k.name = std::move( name );
    k.type = ConfigType::Float;
    k.default_value = def;
    k.unit = std::move( unit );
    k.doc = std::move( doc );
    k.min = lo;
    k.max = hi;
    k.min_exclusive = lo_exclusive;
    return k;
}
ConfigKey intKey( std::string name, std::int64_t def, std::string doc, double lo, double hi )
{
    ConfigKey k;
    k.name = std::move( name );
    k.type = ConfigType::Integer;
    k.default_value = def;
    k.doc = std::move( doc );
    k.min = lo;
    k.max = hi;
    return k;
}
ConfigKey boolKey( std::string name, bool def, std::string doc )
{
    ConfigKey k;
    k.name = std::move( name );
    k.type = ConfigType::Boolean;
    k.default_value = def;
    k.doc = std::move( doc );
    return k;
}
ConfigKey stringKey( std::string name, std::string def, std::string doc, std::vector<std::string> choices = {} )
{
    ConfigKey k;
    k.name = std::move( name );
    k.type = ConfigType::String;
    k.default_value = std::move( def );
    k.doc = std::move( doc );
    k.choices = std::move( choices );
    return k;
}
ConfigKey rowsKey( std::string name, std::size_t width, std::string unit, std::string doc, double lo, double hi )
{
    ConfigKey k;
    k.name = std::move( name );
    k.type = ConfigType::FloatRows;
    k.default_value = FloatRows{};
    k.row_width = width;
    k.unit = std::move( unit );
    k.doc = std::move( doc );
    k.min = lo;
    k.max = hi;
    return k;
}

// [run]: the time loop.
std::vector<ConfigKey> runKeys()
{
    return {
        floatKey( "run.t_end_s", 2000.0, "s", "Simulated time at which the run ends.", 0.0, inf, true ),
        floatKey( "run.dt_s", 0.0, "s",
                  "Time step. 0 chooses it: 1/50 of the shortest pair orbital time scale sqrt(r_min^3/(G m_max)); "
                  "the choice and its reason are printed at start. A restart keeps the checkpoint's time step unless "
                  "this is given.",
                  0.0, inf ),
        intKey( "run.max_steps", 0, "Stop after this many steps (0 = no limit; for tests and benchmarks).", 0, 9.2e18 ),
        intKey( "run.step_budget", 1000000000,
                "Refuse to start (or resume) a run that needs more steps than this to reach run.t_end_s "
                "(t_end / dt; 0 = no bound): a time step or stiffness off by orders of magnitude is an error, "
                "not a run that never ends. The paper's 100,000-particle spin-up needs ~1e6.",
                0, 9.2e18 ),
        intKey( "run.seed", 20170101, "Seed of the random number generator (initial conditions).", 0, 9.2e18 ) };
}

// [initial]: initial conditions.
std::vector<ConfigKey> initialKeys()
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

// [gravity]: self-gravity.
std::vector<ConfigKey> gravityKeys()
{
    return { stringKey( "gravity.method", "tree",
                        "Self-gravity evaluation: 'tree' = linear octree with quadrupoles and a Barnes-Hut walk; "
                        "'direct' = O(N^2) summation (exact; small N and tests); 'none' = no self-gravity (e.g. a bed "
                        "under a uniform field).",
                        { "tree", "direct", "none" } ),
             floatKey( "gravity.theta", 0.5, "",
                       "Opening angle of the tree walk (rms relative force error ~6e-4 at 0.5, ~2.4e-3 at 0.7).", 0.0,
                       1.5, true ),
             intKey( "gravity.leaf_size", 16, "Particles per tree leaf (bucket).", 1, 4096 ),
             intKey( "gravity.group_size", 64,
                     "Particles per walk group of the tree (they share one traversal and its interaction lists; at "
                     "least gravity.leaf_size).",
                     1, 4096 ),
             intKey( "gravity.refresh_steps", 1,
                     "Evaluate self-gravity every this many steps and keep the accelerations in between (1 = every "
                     "step). Rubble piles are quasi-static: larger values trade accuracy for speed.",
                     1, 1e6 ),
             floatKey( "gravity.external_x_m_s2", 0.0, "m/s^2", "Uniform external field, x component.", -1e308, 1e308 ),
             floatKey( "gravity.external_y_m_s2", 0.0, "m/s^2", "Uniform external field, y component.", -1e308, 1e308 ),
             floatKey( "gravity.external_z_m_s2", 0.0, "m/s^2",
                       "Uniform external field, z component (-9.80665 for the paper's 1 g shaking).", -1e308, 1e308 ),
             floatKey( "gravity.external_ramp_s", 0.0, "s",
                       "The uniform field grows linearly from 0 to its value over this time (0 = on at once): loads a "
                       "loose pile quasi-statically.",
                       0.0, inf ) };
}

// [contact]: the contact law (SPEC "Contact").
std::vector<ConfigKey> contactKeys()
{
    return {
        boolKey( "contact.enabled", true, "Soft-sphere contacts between particles and with walls." ),
        floatKey( "contact.k_n_N_m", 0.0, "N/m",
                  "Normal spring constant k_N. 0 chooses it so that the largest overlap stays below "
                  "contact.overlap_target_fraction of the smallest radius (the choice and its reason are printed).",
                  0.0, inf ),
        stringKey( "contact.stiffness_load", "impact",
                   "Load the automatic k_N must carry: 'static' = central pressure of the settled body (spin-up "
                   "runs); 'impact' = also head-on impacts at the body's escape speed (collapse, shaking).",
                   { "static", "impact" } ),
        floatKey( "contact.load_factor", 1.0, "",
                  "Dynamic load factor on the static load of the automatic k_N (1 + Gamma for a container shaken "
                  "with peak acceleration Gamma g).",
                  1.0, 1e3 ),
        floatKey( "contact.overlap_target_fraction", 0.01, "",
                  "Largest overlap, as a fraction of the smallest radius, the automatic k_N aims at.", 0.0, 0.5, true ),
        floatKey( "contact.steps_per_collision", 40.0, "",
                  "Automatic time step: the collision time pi sqrt(mu_min/k_N) divided by this.", 5.0, 1e6 ),
        floatKey( "contact.kt_over_kn", 2.0 / 7.0, "", "Tangential to normal stiffness k_S/k_N (paper: 2/7).", 0.0,
                  10.0 ),
        floatKey( "contact.eps_n", 0.55, "", "Normal coefficient of restitution.", 0.0, 1.0, true ),
        floatKey( "contact.eps_t", 0.55, "", "Tangential coefficient of restitution.", 0.0, 1.0, true ),
        floatKey( "contact.mu_s", 1.0, "", "Sliding friction coefficient mu_S.", 0.0, 100.0 ),
        floatKey( "contact.mu_t", 1.3, "", "Twisting friction coefficient mu_T (Eq. 12).", 0.0, 100.0 ),
        floatKey( "contact.mu_r", 1.05, "", "Rolling friction coefficient mu_R (Eq. 12).", 0.0, 100.0 ),
        floatKey( "contact.beta", 0.5, "", "Shape parameter beta (Eqs. 11-12).", 0.0, 10.0 ),
        stringKey( "contact.spring_frame", "pair",
                   "How the stored tangential and rolling springs follow the contact frame each step: 'pair' = "
                   "turned with the change of the normal and about the normal by the pair's mean spin (SPEC; "
                   "frame-indifferent: a rigidly spinning, stuck pile keeps its contact forces); 'normal' = only "
                   "projected onto the new tangent plane (the update before the fix; a spinning pile creeps).",
                   { "pair", "normal" } ),
        floatKey( "contact.skin_m", 0.0, "m",
                  "Neighbour-list skin; the list is rebuilt when a particle has moved half of it. 0 = 0.2 r_min.", 0.0,
                  inf ),
        floatKey( "contact.overlap_warn_fraction", 0.01, "",
                  "Warn when the largest overlap exceeds this fraction of the smallest radius.", 0.0, 1.0, true ),
        floatKey( "contact.overlap_stop_fraction", 0.05, "",
                  "Stop with a checkpoint when the largest overlap exceeds this fraction of the smallest radius.", 0.0,
                  1.0, true ) };
}

// [walls]: plane walls and the shaken box.
std::vector<ConfigKey> wallsKeys()
{
    return {
        stringKey( "walls.kind", "none",
                   "Rigid walls: 'none'; 'floor' = the plane z = walls.floor_z_m (particles above); 'shell' = the "
                   "inside of a sphere of walls.shell_radius_m about the origin, oscillating along z when "
                   "walls.shake_amplitude_m > 0; 'planes' = every plane of walls.planes (a walled box: a floor and "
                   "four sides, like LAMMPS's fix wall/gran or LIGGGHTS's primitive walls).",
                   { "none", "floor", "shell", "planes" } ),
        rowsKey( "walls.planes", 6, "m",
                 "Plane walls for walls.kind = 'planes', one row each: [x_m, y_m, z_m, n_x, n_y, n_z] = a point on "
                 "the plane (m) and its normal, pointing to the particles' side (any length but zero; normalised). "
                 "Each wall keeps its own contact history (index = row).",
                 -1e308, 1e308 ),
        floatKey( "walls.floor_z_m", 0.0, "m", "Height of the floor plane.", -1e308, 1e308 ),
        floatKey( "walls.shell_radius_m", 1000.0, "m", "Inner radius of the spherical shell.", 0.0, inf, true ),
        floatKey( "walls.shake_amplitude_m", 0.0, "m", "Amplitude of the shell's oscillation along z.", 0.0, inf ),
        floatKey( "walls.shake_frequency_hz", 0.0, "Hz", "Frequency of the shell's oscillation.", 0.0, inf ) };
}

// [spin]: the spin-up path and its controller (docs/spinup.md).
std::vector<ConfigKey> spinKeys()
{
    return {
        boolKey( "spin.enabled", false,
                 "Hold the main body's spin on the path below (a spin-up run) with the spin controller." ),
        floatKey( "spin.period_start_h", 5.0, "h", "T_start: period while settling (Table 5, path 1).", 0.0, inf,
                  true ),
        floatKey( "spin.period_inter_h", 3.0, "h", "T_inter: period at the end of the fast spin-up.", 0.0, inf, true ),
        floatKey( "spin.period_final_h", 2.26, "h", "T_final: period at the end of the slow spin-up, then held.", 0.0,
                  inf, true ),
        floatKey( "spin.time_start_s", 700.0, "s", "t_start: settling time at T_start.", 0.0, inf ),
        floatKey( "spin.time_inter_s", 7000.0, "s", "t_inter: duration of the fast spin-up to T_inter.", 0.0, inf ),
        floatKey( "spin.time_final_s", 320000.0, "s",
                  "t_final: duration of the slow spin-up to T_final, rests included.", 0.0, inf, true ),
        intKey( "spin.rests", 5, "Number of rests (settle-down times) between the slow spin-up stages.", 0, 1e6 ),
        floatKey( "spin.rest_s", 7000.0, "s", "Duration of each rest.", 0.0, inf ),
        stringKey( "spin.table_file", "",
                   "A CSV of 't_s, T_h' rows to use instead of the three-phase path (linear in T between rows)." ),
        floatKey( "spin.shed_distance_factor", 1.5, "",
                  "A particle farther from the main body's centre of mass than this times the body's initial radius "
                  "has been shed: it is left alone from then on.",
                  1.0, inf, true ),
        floatKey( "spin.disruption_axis_drop", 0.1, "",
                  "Global disruption: the main body's b/a or c/a (of its inertia ellipsoid, shed particles "
                  "excluded) falls this far below its value at the first diagnostics row.",
                  0.0, 1.0, true ),
        floatKey( "spin.disruption_packing_drop", 0.02, "",
                  "Global disruption: eta_B falls this far below its value at the first diagnostics row.", 0.0, 1.0,
                  true ),
        floatKey( "spin.hold_from_s", -1.0, "s",
                  "From this time on the period stays at its value then: a hold run branched from a spin-up's "
                  "branch checkpoint (-1 = follow the path).",
                  -1.0, inf ),
        floatKey( "spin.branch_period_max_h", 0.0, "h",
                  "Write a branch checkpoint (branch_T<T>h.h5, listed in branches.csv) each time the prescribed "
                  "period crosses a multiple of spin.branch_step_h between spin.branch_period_min_h and this (0 = "
                  "none): hold runs for the T_c3 search start from them.",
                  0.0, inf ),
        floatKey( "spin.branch_period_min_h", 0.0, "h", "Shortest period of the branch window.", 0.0, inf ),
        floatKey( "spin.branch_step_h", 0.01, "h", "Grid of the branch checkpoints (SPEC: 0.01 h).", 0.0, inf, true ),
        floatKey( "spin.stop_after_disruption_s", 0.0, "s",
                  "End the run this long after global disruption was detected (0 = run to run.t_end_s).", 0.0, inf ) };
}

// [analysis]: the granular diagnostics (eta_B, stresses).
std::vector<ConfigKey> analysisKeys()
{
    return {
        boolKey( "analysis.enabled", true,
                 "Voronoi packing, coordination and stress diagnostics (Eqs. 13-21) at every diagnostics row and "
                 "per-particle fields in snapshots (needs contacts)." ),
        floatKey( "analysis.internal_depth_m", 0.0, "m",
                  "A particle is internal (counts in eta_B) when its centre is deeper than this below the shape's "
                  "surface. 0 = 2 r_max.",
                  0.0, inf ),
        floatKey( "analysis.interval_s", 600.0, "s",
                  "Simulated time between analysis passes (they fill the analysis columns of the diagnostics "
                  "rows at or after each multiple, and of the first and last rows; other rows hold NaN). 0 = every "
                  "diagnostics row. 600 s keeps a 50,000-particle pass (~0.8 s) below 10% of a run at dt ~0.5 s.",
                  0.0, inf ),
        intKey( "analysis.rve_particles", 300, "Target number of particles per representative volume element.", 1,
                1e9 ) };
}

// [build]: rubble-pile models (docs/builder.md).
std::vector<ConfigKey> buildKeys()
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

// [output]: files and progress.
std::vector<ConfigKey> outputKeys()
{
    return { stringKey( "output.dir", "output", "Directory for snapshots, checkpoints and the diagnostics table." ),
             floatKey( "output.snapshot_interval_s", 600.0, "s",
                       "Simulated time between snapshots (0 = first and last only).", 0.0, inf ),
             floatKey( "output.checkpoint_interval_s", 1500.0, "s",
                       "Simulated time between checkpoints (0 = at the end only).", 0.0, inf ),
             floatKey( "output.checkpoint_wall_interval_s", 900.0, "s",
                       "Also checkpoint after this much wall-clock time (0 = never on wall time).", 0.0, inf ),
             floatKey( "output.diagnostics_interval_s", 30.0, "s",
                       "Simulated time between rows of the diagnostics table.", 0.0, inf, true ),
             floatKey( "output.progress_interval_wall_s", 5.0, "s", "Wall-clock time between progress lines on stderr.",
                       0.0, inf, true ) };
}

// [safety]: health checks.
std::vector<ConfigKey> safetyKeys()
{
    return { floatKey( "safety.max_distance_m", 0.0, "m",
                       "A particle farther than this from the centre of mass stops the run with a checkpoint "
                       "(a numerical blow-up). 0 = 1000 times the initial radius of the system.",
                       0.0, inf ) };
}
} // namespace

const std::vector<ConfigKey>& configSchema()
{
    static const std::vector<ConfigKey> schema = []
    {
        std::vector<ConfigKey> all;
        for ( auto section : { runKeys, initialKeys, gravityKeys, contactKeys, wallsKeys, spinKeys, analysisKeys,
                               buildKeys, outputKeys, safetyKeys } )
            for ( auto& k : section() )
                all.push_back( std::move( k ) );
        return all;
    }();
    return schema;
}
} // namespace rubble
