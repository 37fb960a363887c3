// The rubble-pile builder: size distributions, HCP lattices, carving and density scaling (Table 2),
// and the random-packing procedure (collapse, shake, settle) on a small pile.
#include "analysis/DidymosModel.hpp"
#include "analysis/ShapeModel.hpp"
#include "core/Error.hpp"
#include "core/Random.hpp"
#include "core/Units.hpp"
#include "core/app/pile/HcpLattice.hpp"
#include "core/app/pile/PileBuilder.hpp"
#include "core/app/pile/RadiusDistribution.hpp"
#include "core/app/pile/RandomPacking.hpp"
#include "core/app/run/GranularDiagnostics.hpp"
#include "core/app/run/InitialConditions.hpp"

#include "TestHelpers.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

namespace fs = std::filesystem;
using namespace rubble;

namespace
{
const std::string kShapes = test::kShapeDataDir;

std::string scratch( const std::string& name ) { return test::freshDir( "builder/" + name ); }
constexpr double kHcp = 0.74048049; // pi / (3 sqrt 2)
} // namespace

TEST( RadiusDistribution, PowerLawPassesKolmogorovSmirnov )
{
    const RadiusDistribution d{ 4.0, 32.0, -3.0 };
    Random rng( 11 );
    std::vector<double> r( 20000 );
    double cube = 0;
    for ( auto& x : r )
    {
        x = d.sample( rng );
        ASSERT_GE( x, 4.0 );
        ASSERT_LE( x, 32.0 );
        cube += x * x * x / r.size();
    }
    std::sort( r.begin(), r.end() );
    // Analytic CDF of dN/dr ~ r^-3: F = (4^-2 - r^-2) / (4^-2 - 32^-2).
    double D = 0;
    for ( std::size_t i = 0; i < r.size(); ++i )
    {
        const double F = ( 1.0 / 16 - 1.0 / ( r[i] * r[i] ) ) / ( 1.0 / 16 - 1.0 / 1024 );
        EXPECT_NEAR( d.cdf( r[i] ), F, 1e-12 );
        D = std::max( { D, std::abs( F - double( i ) / r.size() ), std::abs( F - double( i + 1 ) / r.size() ) } );
    }
    EXPECT_LT( D, 1.36 / std::sqrt( double( r.size() ) ) ); // KS at the 5% level
    // The same sample against a wrong law (q = -2) fails the test: the statistic can fail.
    const RadiusDistribution wrong{ 4.0, 32.0, -2.0 };
    double D_wrong = 0;
    for ( std::size_t i = 0; i < r.size(); ++i )
        D_wrong = std::max( D_wrong, std::abs( wrong.cdf( r[i] ) - double( i ) / r.size() ) );
    EXPECT_GT( D_wrong, 5 * 1.36 / std::sqrt( double( r.size() ) ) );
    // <r^3> = int r^0 dr / int r^-3 dr = 28 / ((4^-2 - 32^-2)/2)
    EXPECT_NEAR( d.mean( 3 ), 28.0 / ( ( 1.0 / 16 - 1.0 / 1024 ) / 2 ), 1e-9 );
    EXPECT_NEAR( cube / d.mean( 3 ), 1.0, 0.03 );
}

TEST( HcpLattice, TouchingSpheresFillPiOver3Sqrt2 )
{
    const SpherePacking p = hcpBall( 1.0, 0.0, 30.0 );
    // Nearest neighbours at exactly 2 r: no overlap, 12 touching neighbours inside.
    std::size_t centre = 0;
    for ( std::size_t i = 1; i < p.size(); ++i )
        if ( norm2( p.centre[i] ) < norm2( p.centre[centre] ) )
            centre = i;
    int touching = 0;
    for ( std::size_t i = 0; i < p.size(); ++i )
    {
        const double d = norm( p.centre[i] - p.centre[centre] );
        if ( i != centre )
        {
            EXPECT_GE( d, 2.0 - 1e-9 );
        }
        touching += i != centre && d < 2.0 + 1e-9;
    }
    EXPECT_EQ( touching, 12 );
    // Exact lens volumes at the probe's surface: the fraction in a ball is the lattice's, to the
    // sampling of a finite ball (~1e-3 at R = 20 r).
    EXPECT_NEAR( packingFractionInBall( p, Vec3( 0.3, -0.2, 0.1 ), 20.0 ), kHcp, 3e-3 );
}

TEST( Carving, HcpBallCountFollowsVolumeAndSurfaceTerms )
{
    const double R = 200, r = 5;
    const TriangleMesh sphere = makeSuperellipsoidMesh( R, R, R, 2.0, 192, 96 );
    const MassProperties mp = computeMassProperties( sphere );
    const double S = surfaceArea( sphere ), v = 4.0 / 3.0 * units::pi * r * r * r;
    const SpherePacking lattice = hcpBall( r, 0.0, R + r );
    for ( double f : { 0.0, 0.5, 1.0 } )
    {
        // Centres at least f r deep: eta (V - S f r) / v to first order in the surface term; the
        // rest (curvature, lattice sampling) is a small fraction of one surface layer.
        const double expected = kHcp * ( mp.volume - S * f * r ) / v;
        const double layer = kHcp * S * r / v;
        const auto n = carve( lattice, sphere, f ).size();
        EXPECT_NEAR( double( n ), expected, 0.1 * layer ) << "depth " << f << " r";
    }
}

// The builder's random piles are written along the Morton curve (docs/performance.md, "Particle
// order"): neighbours in space are neighbours in the arrays, every sphere keeps its radius and
// group, and the order depends on the positions only.
TEST( SpherePacking, MortonOrderPutsNeighboursNextToEachOtherAndDependsOnPositionsOnly )
{
    SpherePacking lattice = hcpBall( 1.0, 0.0, 12.0 );
    for ( std::size_t i = 0; i < lattice.size(); ++i )
    {
        lattice.radius[i] = 1.0 + 1e-3 * double( i % 7 ); // (a tag that must travel with its centre)
        lattice.group[i] = int( i % 3 == 0 );
    }
    SpherePacking shuffled = lattice;
    {
        std::vector<std::size_t> order( lattice.size() );
        for ( std::size_t i = 0; i < order.size(); ++i )
            order[i] = i;
        Random rng( 7 );
        for ( std::size_t i = order.size() - 1; i > 0; --i )
            std::swap( order[i], order[static_cast<std::size_t>( rng.uniform() * double( i + 1 ) ) % ( i + 1 )] );
        SpherePacking s;
        for ( const std::size_t i : order )
            s.add( lattice.centre[i], lattice.radius[i], lattice.group[i] );
        shuffled = s;
    }
    auto meanStep = []( const SpherePacking& p )
    {
        double sum = 0;
        for ( std::size_t i = 1; i < p.size(); ++i )
            sum += norm( p.centre[i] - p.centre[i - 1] );
        return sum / double( p.size() - 1 );
    };
    SpherePacking a = shuffled, b = lattice;
    sortIntoMortonOrder( a );
    sortIntoMortonOrder( b );
    ASSERT_EQ( a.size(), lattice.size() );
    EXPECT_GT( meanStep( shuffled ), 8.0 ); // random order: a step is of the order of the ball's radius
    EXPECT_LT( meanStep( a ), 3.5 );        // Morton order: ~1.5 diameters (jumps between octants included)
    for ( std::size_t i = 0; i < a.size(); ++i )
    {
        EXPECT_EQ( a.centre[i][0], b.centre[i][0] ); // the same order from either input
        EXPECT_EQ( a.centre[i][1], b.centre[i][1] );
        EXPECT_EQ( a.centre[i][2], b.centre[i][2] );
        EXPECT_EQ( a.radius[i], b.radius[i] );
        EXPECT_EQ( a.group[i], b.group[i] );
    }
    // Every sphere is there once, with its own radius and group.
    std::vector<std::size_t> seen( lattice.size(), 0 );
    for ( std::size_t i = 0; i < a.size(); ++i )
        for ( std::size_t k = 0; k < lattice.size(); ++k )
            if ( norm( a.centre[i] - lattice.centre[k] ) < 1e-9 )
            {
                ++seen[k];
                EXPECT_EQ( a.radius[i], lattice.radius[k] );
                EXPECT_EQ( a.group[i], lattice.group[k] );
            }
    for ( const std::size_t s : seen )
        EXPECT_EQ( s, 1u );
}

TEST( PileBuilder, ACoarsePileIsFlaggedAndAFineOneIsNot )
{
    // Issue 13: eta_B needs >= 100 internal particles (deeper than 2 r_max) and the stresses >= 4 RVEs.
    // An HCP ball of radius 6 r has ~30 spheres deeper than 2 r (a ball of 4 r: 0.74 x 64); one of
    // 16 r has ~1600 (0.74 x 14^3 / 1.3 ...) and ~10 RVEs of 300.
    const double r = 1.0;
    auto warning = [&]( double R )
    {
        const TriangleMesh ball = makeSuperellipsoidMesh( R, R, R, 2.0, 96, 48 );
        SpherePacking p = hcpBall( r, 0.0, R - r );
        return pileResolutionWarning( p.centre, p.radius, ball, 300 );
    };
    const std::string coarse = warning( 6.0 );
    EXPECT_NE( coarse.find( "too coarse" ), std::string::npos ) << coarse;
    EXPECT_NE( coarse.find( "at least 100 needed" ), std::string::npos ) << coarse;
    EXPECT_EQ( warning( 16.0 ), "" );
    EXPECT_EQ( resolutionWarning( 100, 4 ), "" );
    EXPECT_NE( resolutionWarning( 5000, 3 ), "" ); // enough grains, too few RVEs
}

TEST( PileBuilder, HcpDidymosReproducesTable2GrainDensity )
{
    if ( !fs::exists( kShapes + "/Didymos_A_vert_met.csv" ) )
        GTEST_SKIP() << "shape data not found at " << kShapes;
    const std::string dir = scratch( "hcp" );
    Config c;
    c.set( "build.name=HCP" );
    c.set( "build.packing=hcp" );
    c.set( "build.shape_file=" + kShapes + "/Didymos_A_vert_met.csv" );
    c.set( "build.output=" + dir + "/hcp.h5" );
    const BuildResult r = buildPile( c, true );
    // Table 2: 42062 particles, 2.97 g/cc at 2100 kg/m^3.
    EXPECT_NEAR( r.summary.grain_density / 1000.0, 2.97, 0.05 );
    EXPECT_NEAR( double( r.summary.n ), 42062.0, 0.02 * 42062 );
    const SnapshotData pile = readSnapshot( r.output );
    ASSERT_EQ( pile.particles.numOwned(), r.summary.n );
    double mass = 0;
    for ( Index i = 0; i < pile.particles.numOwned(); ++i )
        mass += pile.particles.mass( i );
    EXPECT_NEAR( mass / ( 2100.0 * 0.24855e9 ), 1.0, 1e-3 ); // rho_B = M_a / V_shape
    const TriangleMesh shape = readPileShape( r.output );
    EXPECT_NEAR( computeMassProperties( shape ).volume / 0.24855e9, 1.0, 1e-3 );
    EXPECT_TRUE( fs::exists( r.report ) );
}

TEST( PileBuilder, DenseCoreIsOneAndAHalfTimesDenserAndKeepsTheBulkDensity )
{
    const std::string dir = scratch( "ppc" );
    Config c;
    c.set( "build.packing=hcp" );
    c.set( "build.core=dense" );
    c.set( "build.target_particles=3000" );
    c.set( "build.output=" + dir + "/ppc.h5" );
    const BuildResult r = buildPile( c, true );
    EXPECT_NEAR( r.summary.core_grain_density / r.summary.grain_density, 1.5, 1e-12 );
    EXPECT_GT( r.summary.n_core, 0u );
    const SnapshotData pile = readSnapshot( r.output );
    double mass = 0;
    for ( Index i = 0; i < pile.particles.numOwned(); ++i )
    {
        const auto& p = pile.particles;
        const double rho = p.mass( i ) / ( 4.0 / 3.0 * units::pi * std::pow( p.radius( i ), 3 ) );
        const double dist =
            std::sqrt( p.x( i, 0 ) * p.x( i, 0 ) + p.x( i, 1 ) * p.x( i, 1 ) + p.x( i, 2 ) * p.x( i, 2 ) );
        EXPECT_EQ( p.group( i ), dist <= 200.0 ? 1 : 0 );
        EXPECT_NEAR( rho, p.group( i ) ? r.summary.core_grain_density : r.summary.grain_density, 1e-9 * rho );
        mass += p.mass( i );
    }
    EXPECT_NEAR( mass / ( 2100.0 * 0.24855e9 ), 1.0, 1e-9 ); // the embedded shape's volume is exact
    // The resolution knob: about the requested count.
    EXPECT_NEAR( double( r.summary.n ), 3000.0, 0.1 * 3000 );
}

TEST( PileBuilder, ResolvedConfigurationBuildsTheSamePileAsItsFile )
{
    // A study writes every job's configuration resolved (all keys, defaults included); a default
    // that means "computed" must survive that (it did not: an explicit 0 margin built a smaller pile).
    const Config file = Config::fromString( "[build]\npacking = \"random\"\n", "file.toml" );
    const Config resolved = Config::fromString( file.resolvedToml(), "resolved.toml" );
    const double r_circ = 419.2, r_max = 87.2;
    EXPECT_DOUBLE_EQ( randomPileRadius( file, r_circ, r_max ), r_circ * 1.05 + r_max );
    EXPECT_DOUBLE_EQ( randomPileRadius( resolved, r_circ, r_max ), randomPileRadius( file, r_circ, r_max ) );
    const Config margin = Config::fromString( "[build]\npile_margin_m = 30.0\n", "margin.toml" );
    EXPECT_DOUBLE_EQ( randomPileRadius( margin, r_circ, r_max ), r_circ + 30.0 + r_max );
}

TEST( PileBuilder, BadInputIsRefusedWithTheKeyNamed )
{
    Config c;
    c.set( "build.packing=hcp" );
    c.set( "build.radius_min_m=4" );
    c.set( "build.radius_max_m=32" );
    try
    {
        buildPile( c, true );
        FAIL() << "an HCP lattice of unequal spheres was accepted";
    }
    catch ( const InputError& e )
    {
        EXPECT_NE( std::string( e.what() ).find( "build.radius_max_m" ), std::string::npos ) << e.what();
    }
}

TEST( RandomPacking, SettledFrictionlessPileIsRandomClosePackedAndResumable )
{
    const std::string dir = scratch( "rcp" );
    RandomPackingParams p;
    p.radii = { 5.0, 5.0, -3.0 };
    p.n_particles = 700;
    p.grain_density = 3400;
    p.shake_cycles = 4;
    p.quiet = true;
    const RandomPackingResult r = buildRandomPacking( p, dir );
    ASSERT_EQ( r.packing.size(), 700u );
    ASSERT_EQ( r.stages.size(), 3u );
    // Interior: a ball two diameters inside the pile's surface (exact lens volumes at its edge).
    const double outer = radiusHolding( r.packing, 0.95 );
    const double eta = packingFractionInBall( r.packing, Vec3(), outer - 4 * 5.0 );
    EXPECT_GE( eta, 0.60 );
    EXPECT_LE( eta, 0.66 );
    std::printf( "settled interior packing fraction %.4f (ball of %.1f m in a pile of %.1f m)\n", eta, outer - 20.0,
                 outer );
    for ( const auto& s : r.stages )
        std::printf( "  %-10s %8llu steps %7.1f s wall %.3g particle-steps/s\n", s.name.c_str(),
                     static_cast<unsigned long long>( s.steps ), s.wall_s, s.particleStepsPerSecond() );
    // A second invocation reruns nothing and gives the same pile.
    const RandomPackingResult again = buildRandomPacking( p, dir );
    for ( const auto& s : again.stages )
        EXPECT_TRUE( s.skipped ) << s.name;
    ASSERT_EQ( again.packing.size(), r.packing.size() );
    for ( std::size_t i = 0; i < r.packing.size(); ++i )
        EXPECT_EQ( norm( again.packing.centre[i] - r.packing.centre[i] ), 0.0 );
    // Other parameters refuse the folder instead of resuming another pile's steps.
    RandomPackingParams other = p;
    other.n_particles = 701;
    EXPECT_THROW( buildRandomPacking( other, dir ), InputError );
}

// Table 4's density study scales the masses of one pile (rho_B = 2100 M_a/M_P): same positions and
// radii, every mass and moment of inertia times rho / 2100, so the bulk density is the new one.
TEST( PileBuilder, OnePileScaledToAnotherBulkDensityKeepsItsArrangement )
{
    const std::string dir = scratch( "density_scaled" );
    Config b;
    b.set( "build.packing=hcp" );
    b.set( "build.core=dense" ); // two grain densities: both scale
    b.set( "build.target_particles=1500" );
    b.set( "build.output=" + dir + "/pile.h5" );
    const BuildResult built = buildPile( b, true );
    const HostState pile = readParticleFile( built.output );

    Config c;
    c.set( "initial.kind=file" );
    c.set( "initial.file=" + built.output );
    c.set( "initial.bulk_density_kg_m3=3000" );
    Random rng( 1 );
    const HostState scaled = makeInitialState( c, rng );
    ASSERT_EQ( scaled.numOwned(), pile.numOwned() );
    double mass = 0;
    for ( Index i = 0; i < pile.numOwned(); ++i )
    {
        for ( int d = 0; d < 3; ++d )
            EXPECT_EQ( scaled.x( i, d ), pile.x( i, d ) );
        EXPECT_EQ( scaled.radius( i ), pile.radius( i ) );
        EXPECT_NEAR( scaled.mass( i ), pile.mass( i ) * 3000.0 / 2100.0, 1e-12 * scaled.mass( i ) );
        EXPECT_NEAR( scaled.inertia( i ), pile.inertia( i ) * 3000.0 / 2100.0, 1e-12 * scaled.inertia( i ) );
        mass += scaled.mass( i );
    }
    EXPECT_NEAR( mass / ( 3000.0 * 0.24855e9 ), 1.0, 1e-9 ); // the embedded shape's volume
    c.set( "initial.bulk_density_kg_m3=0" );                 // 0: the file's masses
    const HostState same = makeInitialState( c, rng );
    EXPECT_EQ( same.mass( 0 ), pile.mass( 0 ) );

    // Bad input: a cloud has no pile to scale; a snapshot that records no density cannot be scaled.
    auto refusal = [&]( const Config& cfg )
    {
        try
        {
            Random r( 1 );
            makeInitialState( cfg, r );
        }
        catch ( const InputError& e )
        {
            return std::string( e.what() );
        }
        return std::string();
    };
    Config cloud;
    cloud.set( "initial.bulk_density_kg_m3=3000" );
    EXPECT_NE( refusal( cloud ).find( "initial.bulk_density_kg_m3" ), std::string::npos ) << refusal( cloud );
    const std::string bare = dir + "/bare.h5";
    writeSnapshot( bare, pile, RunMetadata{} );
    c.set( "initial.file=" + bare );
    c.set( "initial.bulk_density_kg_m3=3000" );
    const std::string why = refusal( c );
    EXPECT_NE( why.find( "bare.h5" ), std::string::npos ) << why;
    EXPECT_NE( why.find( "/pile bulk_density_kg_m3" ), std::string::npos ) << why;
}
