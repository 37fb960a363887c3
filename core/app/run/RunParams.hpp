#pragma once
// Typed views of the configuration sections the run floor reads, each filled by one fromConfig
// beside its keys (RunKeys.cpp, InitialKeys.cpp, AnalysisKeys.cpp; the spin keys: SpinParams;
// gravity, contact, walls: ForceFieldParams; build: BuildParams):
// every key is read in one place, and code passes these structs instead of the whole Config.
#include "analysis/Tessellation.hpp"
#include "core/Config.hpp"

#include <cstddef>
#include <cstdint>
#include <string>

namespace rubble
{
// [run]: the time loop.
struct RunParams
{
    double t_end_s = 0, dt_s = 0; // dt_s 0: chosen by the force field
    std::uint64_t max_steps = 0, step_budget = 0, seed = 0;
    static RunParams fromConfig( const Config& c );
};

// [output] and [safety]: the run's files and its health checks.
struct OutputParams
{
    std::string dir;
    double snapshot_interval_s = 0, checkpoint_interval_s = 0, checkpoint_wall_interval_s = 0;
    double diagnostics_interval_s = 0, progress_interval_wall_s = 0;
    double safety_max_distance_m = 0; // safety.max_distance_m (0: 1000 x the initial radius)
    static OutputParams fromConfig( const Config& c );
};

// [initial]: the state a run starts from.
struct InitialParams
{
    std::string kind; // "cloud", "file", "build"
    std::string file;
    std::size_t n_particles = 0;
    double particle_radius_m = 0, cloud_radius_m = 0, total_mass_kg = 0, spin_period_h = 0;
    double bulk_density_kg_m3 = 0; // 0: the pile's own masses
    // The pile file a run of kind "file" or "build" reads: initial.file, or build.output (the
    // builder's file; read here so that the run floor needs no [build] reader). Empty for "cloud".
    std::string pile_file;
    static InitialParams fromConfig( const Config& c );
};

// [analysis]: the granular diagnostics.
struct AnalysisParams
{
    bool enabled = true;
    double interval_s = 0, internal_depth_m = 0; // internal_depth_m 0: 2 r_max
    std::size_t rve_particles = 0;
    Tessellation tessellation = Tessellation::plain; // analysis.tessellation
    static AnalysisParams fromConfig( const Config& c );
};
} // namespace rubble
