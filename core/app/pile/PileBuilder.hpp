#pragma once
// `rubble build`: a rubble-pile model of an asteroid from its shape model (Zhang et al. 2017,
// Sec. 2.3.2, Table 2). shape -> packing (HCP directly, or the random procedure) -> core variant
// (HCP core for RCPC, denser core for PPC) -> carve (centres r/2 inside the shape) -> grain masses for
// the bulk density rho_B = M_a / V_shape -> the pile file, with a Table-2 row.
#include "BuildParams.hpp"
#include "RandomPacking.hpp"

#include "analysis/ShapeModel.hpp"
#include "core/Config.hpp"

#include <string>
#include <vector>

namespace rubble
{
struct PileSummary // one row of Table 2, plus what a reader needs to trust it
{
    std::string name, shape_source;
    std::size_t n = 0, n_core = 0;
    double r_min = 0, r_max = 0;
    double grain_density = 0, core_grain_density = 0; // kg/m^3 (core: 0 = uniform)
    double bulk_density = 0, total_mass = 0;          // kg/m^3, kg
    double shape_volume = 0, shape_d_eq = 0;          // m^3, m
    double packing_fraction = 0;                      // sum of sphere volumes / V_shape
    double radius_scale = 1;                          // applied by build.target_particles
    std::string markdownRow() const;                  // | name | N | radius | grain density | eta |
    static std::string markdownHeader();
};

struct BuildResult
{
    PileSummary summary;
    std::vector<StageReport> stages;
    std::string output, report;
    double wall_s = 0;
};

// The shape a build uses: the file of build.shape_file (validated, centred, aligned) or the embedded
// Didymos-like body; `notes` receives what was repaired or assumed.
TriangleMesh loadBuildShape( const BuildParams& build, std::vector<std::string>& notes );

// The carved, density-scaled model from a packing (exposed for tests).
struct CarveOptions
{
    double bulk_density = 2100.0, core_radius = 0.0, core_density_ratio = 1.0;
    bool dense_core = false;
};
// Keeps the spheres whose centres lie at least depth_radii of their own radius inside the shape.
SpherePacking carve( const SpherePacking& packing, const TriangleMesh& shape, double depth_radii );
PileSummary summarise( SpherePacking& carved, const TriangleMesh& shape, const CarveOptions& o,
                       std::vector<double>& grain_density );

// Radius of the random pile before carving: r_circ + build.pile_margin_m + r_max, where a margin of 0
// (the default) means 5% of r_circ. A value, not "whether the key was given": a resolved
// configuration, which writes every key, must build the same pile as the file it came from.
double randomPileRadius( const Config& config, double r_circ, double r_max );
double randomPileRadius( const BuildParams& build, double r_circ, double r_max );

BuildResult buildPile( const Config& config, bool quiet = false );

// Reads the /shape group of a pile file (the aligned mesh it was carved from).
TriangleMesh readPileShape( const std::string& pile_file );

// The [build] table and run.seed of a resolved configuration (TOML text): what decides a pile.
std::string buildKeys( const std::string& resolved_toml );

// Whether build.output holds a pile built from these [build] keys and seed (initial.kind = "build"
// reuses it instead of building again).
bool pileIsCurrent( const Config& config );
} // namespace rubble
