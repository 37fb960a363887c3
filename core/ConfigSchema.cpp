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
} // namespace

const std::vector<ConfigKey>& configSchema()
{
    static const std::vector<ConfigKey> schema = {
        // [run]
        floatKey( "run.t_end_s", 2000.0, "s", "Simulated time at which the run ends.", 0.0, inf, true ),
        floatKey( "run.dt_s", 0.0, "s",
                  "Time step. 0 chooses it: 1/50 of the shortest pair orbital time scale sqrt(r_min^3/(G m_max)); "
                  "the choice and its reason are printed at start.",
                  0.0, inf ),
        intKey( "run.max_steps", 0, "Stop after this many steps (0 = no limit; for tests and benchmarks).", 0, 9.2e18 ),
        intKey( "run.seed", 20170101, "Seed of the random number generator (initial conditions).", 0, 9.2e18 ),
        // [initial]
        stringKey( "initial.kind", "cloud",
                   "Initial condition: 'cloud' = uniform random cloud of equal spheres at rest (the embedded "
                   "default); 'file' = particles of an HDF5 snapshot (initial.file).",
                   { "cloud", "file" } ),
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
        // [gravity]
        stringKey( "gravity.method", "direct",
                   "Self-gravity evaluation: 'direct' = O(N^2) summation (exact; the octree arrives with the "
                   "gravity issue).",
                   { "direct" } ),
        // [output]
        stringKey( "output.dir", "output", "Directory for snapshots, checkpoints and the diagnostics table." ),
        floatKey( "output.snapshot_interval_s", 600.0, "s",
                  "Simulated time between snapshots (0 = first and last only).", 0.0, inf ),
        floatKey( "output.checkpoint_interval_s", 1500.0, "s",
                  "Simulated time between checkpoints (0 = at the end only).", 0.0, inf ),
        floatKey( "output.checkpoint_wall_interval_s", 900.0, "s",
                  "Also checkpoint after this much wall-clock time (0 = never on wall time).", 0.0, inf ),
        floatKey( "output.diagnostics_interval_s", 30.0, "s", "Simulated time between rows of the diagnostics table.",
                  0.0, inf, true ),
        floatKey( "output.progress_interval_wall_s", 5.0, "s", "Wall-clock time between progress lines on stderr.", 0.0,
                  inf, true ),
        // [safety]
        floatKey( "safety.max_distance_m", 0.0, "m",
                  "A particle farther than this from the centre of mass stops the run with a checkpoint "
                  "(a numerical blow-up). 0 = 1000 times the initial radius of the system.",
                  0.0, inf ),
    };
    return schema;
}
} // namespace rubble
