// The keys of the granular diagnostics (read by GranularDiagnostics).
#include "RunConfigSections.hpp"
#include "RunParams.hpp"

#include "core/ConfigKeys.hpp"

namespace rubble
{
using namespace config_keys;

// [analysis]: the granular diagnostics (eta_B, stresses).
std::vector<ConfigKey> analysisConfigKeys()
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
                  "rows at or after each multiple, and of the first and last rows; other rows hold NaN; so an interval "
                  "shorter than output.diagnostics_interval_s analyses every row and no more). 0 = every "
                  "diagnostics row. 600 s keeps a 50,000-particle pass (~0.8 s) below 10% of a run at dt ~0.5 s.",
                  0.0, inf ),
        intKey( "analysis.rve_particles", 300, "Target number of particles per representative volume element.", 1,
                1e9 ),
        stringKey( "analysis.tessellation", "plain",
                   "The cells of Eqs. 13-15: 'plain' Voronoi cells (the paper's; Voro++ container) or 'radical' "
                   "(Laguerre/power) cells, whose faces between two spheres are their radical planes (Voro++ "
                   "container_poly). The same for equal radii; for a mixture a plain cell can be smaller than its "
                   "sphere (eta_i > 1 for boulders), a radical cell holds it (docs/physics.md, 'Packing of a "
                   "mixture').",
                   { "plain", "radical" } ) };
}

AnalysisParams AnalysisParams::fromConfig( const Config& c )
{
    AnalysisParams p;
    p.enabled = c.getBool( "analysis.enabled" );
    p.interval_s = c.getFloat( "analysis.interval_s" );
    p.internal_depth_m = c.getFloat( "analysis.internal_depth_m" );
    p.rve_particles = static_cast<std::size_t>( c.getInt( "analysis.rve_particles" ) );
    p.tessellation = c.getString( "analysis.tessellation" ) == "radical" ? Tessellation::radical : Tessellation::plain;
    return p;
}
} // namespace rubble
