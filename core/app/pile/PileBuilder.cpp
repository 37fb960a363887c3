#include "PileBuilder.hpp"

#include "HcpLattice.hpp"

#include "analysis/DidymosModel.hpp"
#include "analysis/MeshDistance.hpp"
#include "analysis/ShapeIO.hpp"
#include "core/Error.hpp"
#include "core/Hdf5File.hpp"
#include "core/Units.hpp"
#include "core/app/run/GranularDiagnostics.hpp"
#include "core/app/run/InitialConditions.hpp"
#include "core/app/run/RunParams.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace fs = std::filesystem;

namespace rubble
{
namespace
{
std::string num( const char* f, double v )
{
    char buf[64];
    std::snprintf( buf, sizeof buf, f, v );
    return buf;
}

// The paper's HCP core radius check and the packing fractions the builder plans with.
constexpr double kHcpFraction = 0.74048; // pi / (3 sqrt 2)
constexpr double kRandomFraction = 0.62; // a settled frictionless random pile, interior
} // namespace

std::string PileSummary::markdownHeader()
{
    return "| Rubble-pile model | N | Particle radius (m) | Grain density (g/cc) | Packing fraction | Shape |\n"
           "|---|---|---|---|---|---|\n";
}

std::string PileSummary::markdownRow() const
{
    const std::string radius =
        r_max > r_min * ( 1 + 1e-9 ) ? num( "%.3g", r_min ) + "–" + num( "%.3g", r_max ) : num( "%.4g", r_min );
    const std::string rho = core_grain_density > 0 ? "(" + num( "%.2f", grain_density / 1000 ) + ", " +
                                                         num( "%.2f", core_grain_density / 1000 ) + ")"
                                                   : num( "%.2f", grain_density / 1000 );
    return "| " + name + " | " + std::to_string( n ) + " | " + radius + " | " + rho + " | " +
           num( "%.4f", packing_fraction ) + " | " + shape_source + " |\n";
}

TriangleMesh loadBuildShape( const BuildParams& b, std::vector<std::string>& notes )
{
    TriangleMesh mesh;
    const std::string& file = b.shape_file;
    if ( file.empty() )
    {
        mesh = makeDidymosLike();
        notes.push_back( "shape: " + mesh.source + " (no build.shape_file given)" );
    }
    else
    {
        ShapeReadResult r = readShapeModel( file, b.shape_units, b.shape_facets_file );
        mesh = std::move( r.mesh );
        for ( auto& n : r.notes )
            notes.push_back( "shape '" + file + "': " + n );
    }
    centreAndAlign( mesh );
    return mesh;
}

SpherePacking carve( const SpherePacking& packing, const TriangleMesh& shape, double depth_radii )
{
    const MeshDistance dist( shape );
    const double reach = circumscribedRadius( shape );
    SpherePacking out;
    for ( std::size_t i = 0; i < packing.size(); ++i )
        if ( norm( packing.centre[i] ) <= reach && dist.depth( packing.centre[i] ) >= depth_radii * packing.radius[i] )
            out.add( packing.centre[i], packing.radius[i], packing.group[i] );
    return out;
}

PileSummary summarise( SpherePacking& carved, const TriangleMesh& shape, const CarveOptions& o,
                       std::vector<double>& grain_density )
{
    PileSummary s;
    const MassProperties mp = computeMassProperties( shape );
    s.shape_volume = mp.volume;
    s.shape_d_eq = mp.equivalentDiameter();
    s.bulk_density = o.bulk_density;
    s.total_mass = o.bulk_density * mp.volume; // rho_B = M_a / V_shape
    double v_shell = 0, v_core = 0;
    s.r_min = INFINITY;
    for ( std::size_t i = 0; i < carved.size(); ++i )
    {
        if ( o.dense_core )
            carved.group[i] = norm( carved.centre[i] ) <= o.core_radius ? 1 : 0;
        const double v = 4.0 / 3.0 * units::pi * std::pow( carved.radius[i], 3 );
        ( carved.group[i] == 1 ? v_core : v_shell ) += v;
        s.n_core += carved.group[i] == 1;
        s.r_min = std::min( s.r_min, carved.radius[i] );
        s.r_max = std::max( s.r_max, carved.radius[i] );
    }
    s.n = carved.size();
    if ( s.n == 0 )
        throw InputError( "build: no particle centre lies inside the shape (particles too large for it?)" );
    const double ratio = o.dense_core ? o.core_density_ratio : 1.0;
    // M_a = rho_shell (V_shell + ratio V_core): grain density = M_a / sum(4/3 pi r^3) when uniform.
    const double rho_shell = s.total_mass / ( v_shell + ratio * v_core );
    grain_density = { rho_shell, ratio * rho_shell };
    s.grain_density = rho_shell;
    s.core_grain_density = o.dense_core ? ratio * rho_shell : 0.0;
    s.packing_fraction = ( v_shell + v_core ) / mp.volume;
    return s;
}

TriangleMesh readPileShape( const std::string& pile_file ) { return readShapeGroup( pile_file, "/shape" ); }

std::string buildKeys( const std::string& toml )
{
    std::istringstream in( toml );
    std::string line, section, out;
    while ( std::getline( in, line ) )
    {
        if ( !line.empty() && line[0] == '[' )
            section = line;
        else if ( ( section == "[build]" && line.rfind( "max_particles", 0 ) != 0 ) || // (a guard, not the pile)
                  ( section == "[run]" && line.rfind( "seed", 0 ) == 0 ) )
            out += line + "\n";
    }
    return out;
}

bool pileIsCurrent( const Config& c )
{
    const std::string path = BuildParams::fromConfig( c ).output;
    if ( !fs::exists( path ) )
        return false;
    const SnapshotData pile = readSnapshot( path );
    return buildKeys( pile.meta.config_toml ) == buildKeys( c.resolvedToml() );
}

double randomPileRadius( const Config& c, double r_circ, double r_max )
{
    return randomPileRadius( BuildParams::fromConfig( c ), r_circ, r_max );
}

double randomPileRadius( const BuildParams& b, double r_circ, double r_max )
{
    const double margin = b.pile_margin_m;
    return r_circ + ( margin > 0 ? margin : 0.05 * r_circ ) + r_max;
}

namespace
{
// How many spheres the build would place, estimated before placing any, refused past
// build.max_particles or this machine's memory with the figures and the likely cause (issue 15
// item 16: a model in metres read with build.shape_units = "km" asked for ~5e13 lattice sites).
void checkBuildSize( const BuildParams& b, bool hcp, const RadiusDistribution& radii, double r_circ, double r_pile )
{
    const double ball = hcp ? r_circ + radii.r_min : r_pile;
    const double eta = hcp ? kHcpFraction : kRandomFraction;
    const double n = eta * ball * ball * ball / radii.mean( 3 );
    const double bound = double( b.max_particles );
    if ( bound > 0 && n > bound )
        throw InputError( b.source + ": this build would place about " + num( "%.3g", n ) + " spheres (" +
                          ( hcp ? "an HCP lattice" : "a random pile" ) + " of radius " + num( "%.4g", ball ) +
                          " m around the shape, spheres of " + num( "%.4g", radii.r_min ) + "-" +
                          num( "%.4g", radii.r_max ) + " m), more than build.max_particles = " + num( "%.3g", bound ) +
                          ": check build.shape_units (\"" + b.shape_units +
                          "\") against the shape file's numbers, and build.radius_min_m / build.radius_max_m or "
                          "build.target_particles; raise build.max_particles (0 = no bound) to build it anyway" );
    if ( n < 9.2e18 )
        checkMemoryFor( static_cast<Index>( n ), b.source + ": the build's estimated particle count" );
}
} // namespace

namespace
{
// The radius distribution of build.radius_*, checked against the packing (HCP needs equal radii).
RadiusDistribution checkedRadii( const BuildParams& b, bool hcp, const std::string& core )
{
    RadiusDistribution radii{ b.radius_min_m, b.radius_max_m, b.size_exponent };
    if ( radii.r_max < radii.r_min )
        throw InputError( b.source + ": build.radius_max_m = " + std::to_string( radii.r_max ) +
                          " is below build.radius_min_m = " + std::to_string( radii.r_min ) );
    if ( ( hcp || core == "hcp" ) && !radii.monodisperse() )
        throw InputError( b.source +
                          ": an HCP lattice (build.packing = \"hcp\" or build.core = \"hcp\") needs "
                          "equal radii; got build.radius_min_m = " +
                          std::to_string( radii.r_min ) + ", build.radius_max_m = " + std::to_string( radii.r_max ) );
    if ( hcp && core != "none" && core != "dense" )
        throw InputError( b.source + ": build.core = \"" + core + "\" needs build.packing = \"random\"" );
    return radii;
}

// The collapse-shake-settle parameters (build.* keys) of a random pile of radius r_pile.
RandomPackingParams randomPackingParams( const BuildParams& b, std::uint64_t seed, const RadiusDistribution& radii,
                                         double r_pile, bool quiet )
{
    RandomPackingParams p;
    p.radii = radii;
    p.n_particles = static_cast<std::size_t>( std::ceil( kRandomFraction * std::pow( r_pile, 3 ) / radii.mean( 3 ) ) );
    p.grain_density = b.bulk_density_kg_m3 / kRandomFraction;
    p.cloud_fill = b.cloud_fill;
    p.eps = b.eps;
    p.steps_per_collision = b.steps_per_collision;
    p.collapse_time_s = b.collapse_time_s;
    p.shake_g = b.shake_gravity_m_s2;
    p.shake_gamma = b.shake_gamma;
    p.shake_frequency_hz = b.shake_frequency_hz;
    p.shake_cycles = b.shake_cycles;
    p.shake_ramp_s = b.shake_ramp_s;
    p.settle_time_s = b.settle_time_s;
    p.seed = seed;
    p.quiet = quiet;
    return p;
}

// RCPC: the random spheres that would overlap an HCP ball of the core's radius give way to it (a
// true overlap test, so that random spheres stay in the lattice's dimples).
SpherePacking withHcpCore( const SpherePacking& packing, double r, double gap, double core_radius )
{
    SpherePacking merged = hcpBall( r, gap, core_radius - r, 1 );
    const std::size_t n_core = merged.size();
    for ( std::size_t i = 0; i < packing.size(); ++i )
    {
        const double ri = packing.radius[i], di = norm( packing.centre[i] );
        bool free = di >= core_radius + ri;
        if ( !free && di > core_radius - ri )
        {
            free = true;
            for ( std::size_t k = 0; k < n_core && free; ++k )
            {
                const double s = ri + merged.radius[k];
                free = norm2( packing.centre[i] - merged.centre[k] ) >= s * s;
            }
        }
        if ( free )
            merged.add( packing.centre[i], ri, 0 );
    }
    return merged;
}

// The pile: a snapshot at rest (runs start from it: initial.kind = "file"), plus /pile and /shape.
void writePileFile( const BuildResult& res, const SpherePacking& carved, const std::vector<double>& rho,
                    const Config& c, const TriangleMesh& shape, double core_radius_m )
{
    if ( fs::path( res.output ).has_parent_path() )
        fs::create_directories( fs::path( res.output ).parent_path() );
    const PileSummary& s = res.summary;
    writeSnapshot( res.output, stateFromPacking( carved, rho ), RunMetadata{ 0.0, 0, 0.0, c.resolvedToml() }, nullptr,
                   [&]( Hdf5File& f )
                   {
                       f.createGroup( "/pile" );
                       f.writeAttribute( "/pile", "name", s.name );
                       f.writeAttribute( "/pile", "shape_source", s.shape_source );
                       f.writeAttribute( "/pile", "n_particles", std::uint64_t( s.n ) );
                       f.writeAttribute( "/pile", "n_core", std::uint64_t( s.n_core ) );
                       f.writeAttribute( "/pile", "radius_min_m", s.r_min );
                       f.writeAttribute( "/pile", "radius_max_m", s.r_max );
                       f.writeAttribute( "/pile", "grain_density_kg_m3", s.grain_density );
                       f.writeAttribute( "/pile", "core_grain_density_kg_m3", s.core_grain_density );
                       f.writeAttribute( "/pile", "core_radius_m", core_radius_m );
                       f.writeAttribute( "/pile", "bulk_density_kg_m3", s.bulk_density );
                       f.writeAttribute( "/pile", "total_mass_kg", s.total_mass );
                       f.writeAttribute( "/pile", "shape_volume_m3", s.shape_volume );
                       f.writeAttribute( "/pile", "packing_fraction", s.packing_fraction );
                       writeShapeGroup( f, "/shape", shape );
                   } );
}

// A report beside the pile: the Table 2 row, the cost of each step, and the notes.
std::string buildReport( const BuildResult& res, const std::vector<std::string>& notes )
{
    const PileSummary& s = res.summary;
    std::ostringstream os;
    os << "# rubble build: " << s.name << "\n\n"
       << PileSummary::markdownHeader() << s.markdownRow() << "\n"
       << "Bulk density " << s.bulk_density << " kg/m^3, shape volume " << num( "%.6g", s.shape_volume / 1e9 )
       << " km^3 (D_eq " << num( "%.1f", s.shape_d_eq ) << " m), total mass " << num( "%.4g", s.total_mass )
       << " kg; core particles " << s.n_core << ".\n\n";
    if ( !res.stages.empty() )
    {
        os << "| step | particles | steps | simulated (s) | wall (s) | particle-steps/s |\n|---|---|---|---|---|---|\n";
        for ( const auto& st : res.stages )
            os << "| " << st.name << " | " << st.particles << " | " << st.steps << " | " << st.simulated_s << " | "
               << num( "%.1f", st.wall_s ) << " | "
               << ( st.skipped ? std::string( "(done earlier)" ) : num( "%.3g", st.particleStepsPerSecond() ) )
               << " |\n";
        os << "\n";
    }
    os << "Total wall time of this invocation: " << num( "%.1f", res.wall_s ) << " s.\n";
    for ( const auto& n : notes )
        os << "\n- " << n;
    os << "\n";
    return os.str();
}
} // namespace

BuildResult buildPile( const Config& c, bool quiet )
{
    const auto t0 = std::chrono::steady_clock::now();
    BuildResult res;
    std::vector<std::string> notes;
    const BuildParams b = BuildParams::fromConfig( c );
    const TriangleMesh shape = loadBuildShape( b, notes );
    const MassProperties mp = computeMassProperties( shape );
    const bool hcp = b.packing == "hcp";
    const std::string& core = b.core;
    RadiusDistribution radii = checkedRadii( b, hcp, core );
    // Resolution knob: the same configuration at any particle count.
    const auto target = b.target_particles;
    double scale = 1.0;
    if ( target > 0 )
    {
        const double eta = hcp ? kHcpFraction : kRandomFraction;
        scale = std::cbrt( eta * mp.volume / ( double( target ) * 4.0 / 3.0 * units::pi * radii.mean( 3 ) ) );
        radii = radii.scaled( scale );
        notes.push_back( "build.target_particles = " + std::to_string( target ) + ": radii scaled by " +
                         num( "%.4g", scale ) + " to " + num( "%.4g", radii.r_min ) + "-" + num( "%.4g", radii.r_max ) +
                         " m" );
    }
    const double r_circ = circumscribedRadius( shape );
    const double core_radius = b.core_radius_m;
    const double gap = b.hcp_gap_fraction;
    if ( !quiet )
        for ( const auto& n : notes )
            std::fprintf( stderr, "rubble build: %s\n", n.c_str() );

    checkBuildSize( b, hcp, radii, r_circ, hcp ? 0.0 : randomPileRadius( b, r_circ, radii.r_max ) );
    SpherePacking packing;
    if ( hcp )
        packing = hcpBall( radii.r_min, gap, r_circ + radii.r_min );
    else
    {
        const double r_pile = randomPileRadius( b, r_circ, radii.r_max );
        const RandomPackingParams p = randomPackingParams( b, RunParams::fromConfig( c ).seed, radii, r_pile, quiet );
        if ( !quiet )
            std::fprintf( stderr,
                          "rubble build: random pile of %zu spheres (radius %.4g m to hold the shape's "
                          "circumscribed radius %.4g m)\n",
                          p.n_particles, r_pile, r_circ );
        RandomPackingResult r = buildRandomPacking( p, b.work_dir );
        packing = std::move( r.packing );
        res.stages = std::move( r.stages );
        const double held = radiusHolding( packing, 0.97 );
        if ( held < r_circ )
            notes.push_back( "WARNING: the settled pile (97% of its volume within " + num( "%.4g", held ) +
                             " m) may not cover the shape (circumscribed radius " + num( "%.4g", r_circ ) +
                             " m): raise build.pile_margin_m" );
        if ( core == "hcp" )
            packing = withHcpCore( packing, radii.r_min, gap, core_radius );
    }

    SpherePacking carved = carve( packing, shape, b.carve_depth_radii );
    if ( !hcp ) // (a lattice is written row by row, already in order: its piles keep their bits)
        sortIntoMortonOrder( carved );
    CarveOptions o;
    o.bulk_density = b.bulk_density_kg_m3;
    o.dense_core = core == "dense";
    o.core_radius = core_radius;
    o.core_density_ratio = b.core_density_ratio;
    std::vector<double> rho;
    res.summary = summarise( carved, shape, o, rho );
    res.summary.name = b.name;
    res.summary.shape_source =
        b.shape_file.empty() ? "embedded Didymos-like" : fs::path( b.shape_file ).filename().string();
    res.summary.radius_scale = scale;
    {
        std::vector<double> radius( carved.radius.begin(), carved.radius.end() );
        const std::string coarse =
            pileResolutionWarning( carved.centre, radius, shape, AnalysisParams::fromConfig( c ).rve_particles );
        if ( !coarse.empty() )
        {
            notes.push_back( "WARNING: " + coarse );
            if ( !quiet )
                std::fprintf( stderr, "rubble build: WARNING: %s\n", coarse.c_str() );
        }
    }
    res.output = b.output;
    writePileFile( res, carved, rho, c, shape, core == "none" ? 0.0 : core_radius );
    res.wall_s = std::chrono::duration<double>( std::chrono::steady_clock::now() - t0 ).count();
    res.report = ( fs::path( res.output ).replace_extension( ".md" ) ).string();
    writeTextFileAtomic( res.report, buildReport( res, notes ) );
    return res;
}
} // namespace rubble
