#pragma once
// Random packings by the paper's procedure (Zhang et al. 2017, Sec. 2.3.2), each step a run of the
// solver with frictionless, highly inelastic contacts:
//   1. cloud    spheres with the radius distribution placed at random in a ball (fill 0.25);
//   2. collapse self-gravity pulls the cloud together (tree gravity);
//   3. shake    the pile, recentred, inside a rigid spherical shell that just holds it, in a
//               uniform field (1 g, switched on over a ramp so that the loose pile compacts
//               quasi-statically) while the shell oscillates sinusoidally along z;
//   4. settle   shell and field removed, the pile settles under its own gravity alone.
// Every step runs in its own folder under work_dir (its configuration `stage.toml`, snapshots,
// checkpoints, diagnostics, and `done` when finished): a killed build resumes inside the step it was
// in, from that step's last checkpoint, and never reruns a finished step.
#include "RadiusDistribution.hpp"
#include "SpherePacking.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace rubble
{
struct RandomPackingParams
{
    RadiusDistribution radii;
    std::size_t n_particles = 2000;
    double grain_density = 3400.0; // kg/m^3 (only the time scales depend on it)
    double cloud_fill = 0.25;      // solid fraction of the initial cloud
    double eps = 0.2;              // restitution (normal and tangential) of the packing runs
    double steps_per_collision = 20.0;
    double collapse_time_s = 0.0; // 0 = 1.2 free-fall times of the cloud
    double shake_g = 9.80665;     // uniform field during shaking, m/s^2
    double shake_gamma = 0.8;     // peak shell acceleration / shake_g
    double shake_frequency_hz = 1.0;
    double shake_cycles = 10.0;
    double shake_ramp_s = 10.0; // the field grows from 0 over this time first (quasi-static compaction)
    double settle_time_s = 0.0; // 0 = 3 free-fall times of the pile
    std::uint64_t seed = 1;
    bool quiet = false; // no progress lines from the runs
};

struct StageReport
{
    std::string name;
    double simulated_s = 0, wall_s = 0;
    std::uint64_t steps = 0;
    std::size_t particles = 0;
    bool skipped = false; // finished by an earlier invocation
    double particleStepsPerSecond() const { return wall_s > 0 ? double( steps ) * double( particles ) / wall_s : 0.0; }
};

struct RandomPackingResult
{
    SpherePacking packing; // settled, recentred on the origin
    std::vector<StageReport> stages;
};

RandomPackingResult buildRandomPacking( const RandomPackingParams& p, const std::string& work_dir );
} // namespace rubble
