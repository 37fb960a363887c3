// Shape models: readers, validation, mass properties, point-inside / signed distance, the embedded
// Didymos-like body, exact polyhedron gravity and surface slopes — each against an analytic law or
// an independent computation.
#include "analysis/DidymosModel.hpp"
#include "analysis/MeshDistance.hpp"
#include "analysis/MeshIntegrity.hpp"
#include "analysis/PolyhedronGravity.hpp"
#include "analysis/ShapeIO.hpp"
#include "analysis/SurfaceSlopes.hpp"
#include "core/Error.hpp"
#include "core/Random.hpp"
#include "core/Units.hpp"

#include "TestHelpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace rubble;

namespace
{
const std::string kShapes = test::kShapeDataDir;

#define REQUIRE_SHAPES()                                                                                               \
    if ( !fs::exists( kShapes + "/Didymos_A_vert_met.csv" ) )                                                          \
    GTEST_SKIP() << "shape data not found at " << kShapes << " (../shared/data/shapes beside the project)"

std::string scratch( const std::string& name )
{
    static const std::string dir = test::freshDir( "shape" );
    return ( fs::path( dir ) / name ).string();
}

void writeText( const std::string& path, const std::string& text ) { std::ofstream( path ) << text; }

std::string cubeObj( bool flip_one = false, bool drop_one = false, bool inward = false )
{
    // Unit cube, 12 triangles, counter-clockwise seen from outside.
    std::string s = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n";
    const int f[12][3] = { { 1, 3, 2 }, { 1, 4, 3 }, { 5, 6, 7 }, { 5, 7, 8 }, { 1, 2, 6 }, { 1, 6, 5 },
                           { 2, 3, 7 }, { 2, 7, 6 }, { 3, 4, 8 }, { 3, 8, 7 }, { 4, 1, 5 }, { 4, 5, 8 } };
    for ( int k = 0; k < 12; ++k )
    {
        if ( drop_one && k == 5 )
            continue;
        const bool flip = inward || ( flip_one && k == 3 );
        s += "f " + std::to_string( f[k][0] ) + " " + std::to_string( flip ? f[k][2] : f[k][1] ) + " " +
             std::to_string( flip ? f[k][1] : f[k][2] ) + "\n";
    }
    return s;
}

using test::errorOf;
} // namespace

TEST( ShapeModel, DidymosRadarModelVolumeDiameterExtents )
{
    REQUIRE_SHAPES();
    EXPECT_NE(
        errorOf( [&] { readShapeModel( kShapes + "/Didymos_A_facet.csv", "m" ); } ).find( "looks like the facet" ),
        std::string::npos );
    auto r = readShapeModel( kShapes + "/Didymos_A_vert_met.csv", "m" );
    EXPECT_EQ( r.mesh.vertices.size(), 1000u );
    EXPECT_EQ( r.mesh.facets.size(), 1996u );
    const Vec3 ext_file = meshExtents( r.mesh );
    const MassProperties mp = centreAndAlign( r.mesh );
    EXPECT_NEAR( mp.volume / 0.24855e9, 1.0, 1e-3 );
    EXPECT_NEAR( mp.equivalentDiameter(), 780.1, 0.5 );
    EXPECT_NEAR( mp.centroid.x, 0.0, 1e-6 );
    EXPECT_NEAR( mp.centroid.z, 0.0, 1e-6 );
    // Extents (832 x 838 x 786 m) in the model's frame; after alignment the spin axis is z.
    EXPECT_NEAR( ext_file.x, 832.0, 1.0 );
    EXPECT_NEAR( ext_file.y, 838.0, 1.0 );
    EXPECT_NEAR( ext_file.z, 786.0, 1.0 );
    const Vec3 ext = meshExtents( r.mesh );
    EXPECT_NEAR( ext.z, 786.0, 5.0 );
    EXPECT_GT( mp.moments[2], mp.moments[1] );
    // Aligned: the inertia tensor is diagonal.
    EXPECT_LT( std::abs( mp.inertia[0][1] ) + std::abs( mp.inertia[0][2] ) + std::abs( mp.inertia[1][2] ),
               1e-9 * mp.moments[2] );
}

TEST( ShapeModel, ObjModelsInKilometres )
{
    REQUIRE_SHAPES();
    // D_eq from the data README; 'auto' reads these small-body OBJ files as km.
    const std::pair<const char*, double> models[] = {
        { "bennu.obj", 491.8 }, { "KW4Alpha.obj", 1316.7 }, { "ryugu_test.obj", 896.2 } };
    for ( const auto& [file, d_eq] : models )
    {
        auto r = readShapeModel( kShapes + "/" + file );
        EXPECT_NEAR( computeMassProperties( r.mesh ).equivalentDiameter(), d_eq, 0.6 ) << file;
        bool said_km = false;
        for ( const auto& n : r.notes )
            said_km |= n.find( "km" ) != std::string::npos;
        EXPECT_TRUE( said_km ) << file;
    }
    // Ryugu has 8 stray vertices: dropped, and said so.
    auto ryugu = readShapeModel( kShapes + "/ryugu_test.obj", "km" );
    EXPECT_EQ( ryugu.mesh.vertices.size(), 2976u - 8u );
    ASSERT_FALSE( ryugu.notes.empty() );
    EXPECT_NE( ryugu.notes.back().find( "dropped 8 unreferenced" ), std::string::npos );
}

TEST( ShapeModel, BadMeshesAreRejectedWithClearMessages )
{
    const std::string ok = scratch( "cube.obj" );
    writeText( ok, cubeObj() );
    auto cube = readShapeModel( ok, "m" );
    const MassProperties mp = computeMassProperties( cube.mesh );
    EXPECT_NEAR( mp.volume, 1.0, 1e-14 );
    EXPECT_NEAR( mp.centroid.x, 0.5, 1e-14 );
    EXPECT_NEAR( mp.moments[0], 1.0 / 6.0, 1e-14 ); // cube: I = m s^2 / 6 about any axis
    EXPECT_NEAR( mp.moments[2], 1.0 / 6.0, 1e-14 );

    const std::string open = scratch( "open.obj" );
    writeText( open, cubeObj( false, true ) );
    EXPECT_NE( errorOf( [&] { readShapeModel( open, "m" ); } ).find( "open" ), std::string::npos );

    const std::string twisted = scratch( "twisted.obj" );
    writeText( twisted, cubeObj( true ) );
    const std::string msg = errorOf( [&] { readShapeModel( twisted, "m" ); } );
    EXPECT_NE( msg.find( "inconsistent winding" ), std::string::npos ) << msg;
    EXPECT_NE( msg.find( "twisted.obj" ), std::string::npos ) << msg;

    const std::string inward = scratch( "inward.obj" );
    writeText( inward, cubeObj( false, false, true ) );
    auto flipped = readShapeModel( inward, "m" );
    EXPECT_NEAR( computeMassProperties( flipped.mesh ).volume, 1.0, 1e-14 );
    EXPECT_NE( flipped.notes.back().find( "flipped" ), std::string::npos );

    const std::string degenerate = scratch( "degenerate.obj" );
    writeText( degenerate, cubeObj() + "v 2 0 0\nf 1 2 9\n" );
    EXPECT_NE( errorOf( [&] { readShapeModel( degenerate, "m" ); } ).find( "degenerate" ), std::string::npos );

    const std::string bad_index = scratch( "bad_index.obj" );
    writeText( bad_index, cubeObj() + "f 1 2 x\n" );
    EXPECT_NE( errorOf( [&] { readShapeModel( bad_index, "m" ); } ).find( "bad_index.obj:21" ), std::string::npos );

    // Issue 15 item 11: two overlapping closed bodies (volume counted twice), and one surface that
    // passes through itself (the cube's corner (1, 1, 1) pushed down through its bottom face).
    std::string two = cubeObj();
    for ( const char* v : { "0.5 0.5 0.5", "1.5 0.5 0.5", "1.5 1.5 0.5", "0.5 1.5 0.5", "0.5 0.5 1.5", "1.5 0.5 1.5",
                            "1.5 1.5 1.5", "0.5 1.5 1.5" } )
        two += std::string( "v " ) + v + "\n";
    std::istringstream faces( cubeObj() );
    for ( std::string line; std::getline( faces, line ); )
        if ( line[0] == 'f' )
        {
            int a, b, c;
            std::sscanf( line.c_str(), "f %d %d %d", &a, &b, &c );
            two +=
                "f " + std::to_string( a + 8 ) + " " + std::to_string( b + 8 ) + " " + std::to_string( c + 8 ) + "\n";
        }
    const std::string overlapping = scratch( "two_cubes.obj" );
    writeText( overlapping, two );
    const std::string two_msg = errorOf( [&] { readShapeModel( overlapping, "m" ); } );
    EXPECT_NE( two_msg.find( "2 separate closed surfaces" ), std::string::npos ) << two_msg;

    std::string pierced = cubeObj();
    pierced.replace( pierced.find( "v 1 1 1" ), 7, "v 0.5 0.5 -1" );
    const std::string through = scratch( "pierced.obj" );
    writeText( through, pierced );
    const std::string pierced_msg = errorOf( [&] { readShapeModel( through, "m" ); } );
    EXPECT_NE( pierced_msg.find( "intersects itself" ), std::string::npos ) << pierced_msg;
    EXPECT_EQ( firstCrossingFacets( cube.mesh ).first, -1 ); // the plain cube is simple

    // Found by tests/fuzz/fuzz_mesh.cpp: a facet index beyond int (undefined conversion before).
    const std::string big_v = scratch( "big_vert.csv" ), big_f = scratch( "big_facet.csv" );
    writeText( big_v, "0,0,0,0\n0,1,0,0\n0,0,1,0\n0,0,0,1\n" );
    writeText( big_f, "1,2,3\n1,2,649447000000\n2,3,4\n3,1,4\n" );
    const std::string big_msg = errorOf( [&] { readShapeModel( big_v, "m", big_f ); } );
    EXPECT_NE( big_msg.find( "big_facet.csv:2: index" ), std::string::npos ) << big_msg;

    const std::string vert = scratch( "lonely_vert.csv" );
    writeText( vert, "0,0,0,0\n" );
    EXPECT_NE( errorOf( [&] { readShapeModel( vert, "m" ); } ).find( "facet CSV" ), std::string::npos );
    EXPECT_NE( errorOf( [&] { readShapeModel( ok, "miles" ); } ).find( "accepted: m, km, auto" ), std::string::npos );
}

TEST( MeshDistance, AgreesWithAnalyticEllipsoidAndWindingNumber )
{
    const double a = 400, b = 300, c = 250;
    const TriangleMesh mesh = makeSuperellipsoidMesh( a, b, c, 2.0, 128, 64 );
    std::vector<std::string> notes;
    TriangleMesh checked = mesh;
    validateMesh( checked, notes );
    EXPECT_TRUE( notes.empty() );
    const MeshDistance dist( mesh );
    Random rng( 7 );
    int tested = 0;
    for ( int k = 0; k < 4000; ++k )
    {
        const Vec3 p( rng.uniform( -1.2 * a, 1.2 * a ), rng.uniform( -1.2 * b, 1.2 * b ),
                      rng.uniform( -1.2 * c, 1.2 * c ) );
        const double level = std::sqrt( p.x * p.x / ( a * a ) + p.y * p.y / ( b * b ) + p.z * p.z / ( c * c ) );
        const bool inside = dist.contains( p );
        // Independent test: the solid-angle winding number, everywhere (also near the surface).
        EXPECT_EQ( inside, windingNumber( mesh, p ) > 0.5 ) << p.x << " " << p.y << " " << p.z;
        // Analytic ellipsoid, away from the band where the inscribed mesh may differ (chord error
        // of a 128 x 64 mesh: < 1e-3 of the radius).
        if ( std::abs( level - 1.0 ) > 0.005 )
        {
            EXPECT_EQ( inside, level < 1.0 );
            ++tested;
        }
    }
    EXPECT_GT( tested, 3800 );
}

TEST( MeshDistance, SignedDistanceOfASphere )
{
    const double R = 100;
    const TriangleMesh mesh = makeSuperellipsoidMesh( R, R, R, 2.0, 192, 96 );
    const MeshDistance dist( mesh );
    Random rng( 3 );
    for ( int k = 0; k < 2000; ++k )
    {
        const Vec3 p( rng.uniform( -2 * R, 2 * R ), rng.uniform( -2 * R, 2 * R ), rng.uniform( -2 * R, 2 * R ) );
        // The mesh lies between the sphere and its chords: within R (1 - cos(pi/96)) ~ 0.054 m.
        EXPECT_NEAR( dist.signedDistance( p ), norm( p ) - R, 0.06 );
    }
}

TEST( DidymosModel, EmbeddedShapeMatchesTheRadarModelsBulkFigures )
{
    TriangleMesh m = makeDidymosLike();
    std::vector<std::string> notes;
    validateMesh( m, notes );
    EXPECT_TRUE( notes.empty() ); // closed, outward, nothing to repair
    const MassProperties mp = computeMassProperties( m );
    EXPECT_NEAR( mp.volume / 0.24855e9, 1.0, 1e-12 );
    EXPECT_NEAR( mp.equivalentDiameter(), 780.1, 0.1 );
    const Vec3 e = meshExtents( m );
    EXPECT_NEAR( e.x, 832.0, 1.0 );
    EXPECT_NEAR( e.y, 838.0, 1.0 );
    EXPECT_NEAR( e.z, 786.0, 1.0 );
    const double n = didymosLikeExponent( DidymosLikeParams() );
    EXPECT_GT( n, 1.0 );
    EXPECT_LT( n, 2.0 );                       // a spinning top: fuller at the equator than an ellipsoid of these axes
    EXPECT_GT( mp.moments[2], mp.moments[1] ); // spins about z
}

TEST( PolyhedronGravity, FineSphereMatchesPointMassOutsideAndLinearFieldInside )
{
    const double R = 500, rho = 2000;
    const TriangleMesh mesh = makeSuperellipsoidMesh( R, R, R, 2.0, 192, 96 );
    const double M = rho * computeMassProperties( mesh ).volume;
    const PolyhedronGravity grav( mesh, rho );
    for ( double r : { 1.5 * R, 2.0 * R, 5.0 * R } )
    {
        const Vec3 p = r * Vec3( 0.48, -0.6, 0.64 );
        const auto f = grav.at( p );
        // Outside: the multipoles of the faceted sphere (~1e-4 of the monopole at 1.5 R) only.
        EXPECT_NEAR( norm( f.acceleration ) / ( units::G * M / ( r * r ) ), 1.0, 2e-4 ) << r;
        EXPECT_NEAR( dot( f.acceleration, p ) / ( norm( f.acceleration ) * r ), -1.0, 1e-6 ); // points inward
        EXPECT_NEAR( f.potential / ( units::G * M / r ), 1.0, 2e-4 );
        EXPECT_NEAR( f.laplacian, 0.0, 1e-12 * units::G * rho );
    }
    for ( double r : { 0.1 * R, 0.5 * R, 0.9 * R } )
    {
        const Vec3 p = r * Vec3( 0.0, 0.6, -0.8 );
        const auto f = grav.at( p );
        // Interior of a uniform ball: g = -(4 pi / 3) G rho r (the mesh is ~1e-4 short of the ball).
        EXPECT_NEAR( norm( f.acceleration ) / ( 4.0 / 3.0 * units::pi * units::G * rho * r ), 1.0, 2e-3 ) << r;
        EXPECT_NEAR( f.laplacian / ( -4.0 * units::pi * units::G * rho ), 1.0, 1e-9 );
        // U = 2 pi G rho (R^2 - r^2 / 3)
        EXPECT_NEAR( f.potential / ( 2.0 * units::pi * units::G * rho * ( R * R - r * r / 3.0 ) ), 1.0, 1e-3 );
    }
}

TEST( PolyhedronGravity, CubeMatchesQuadratureAndItsOwnPotential )
{
    const std::string path = scratch( "cube_for_gravity.obj" );
    writeText( path, cubeObj() );
    auto cube = readShapeModel( path, "m" );
    const double rho = 1.0 / units::G; // G rho = 1
    const PolyhedronGravity grav( cube.mesh, rho );
    // Independent: 3-D Gauss-Legendre quadrature (8 points per axis on 4^3 sub-cubes) of
    // g = int (x' - p)/|x' - p|^3 dV' for points outside the unit cube.
    const double gx[8] = { -0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                           0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363 };
    const double gw[8] = { 0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                           0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763 };
    for ( const Vec3& p : { Vec3( 1.6, 0.5, 0.5 ), Vec3( 2.0, 1.7, -0.4 ), Vec3( -0.6, 0.3, 1.9 ) } )
    {
        Vec3 g;
        double u = 0;
        const int sub = 4;
        for ( int a = 0; a < sub; ++a )
            for ( int b = 0; b < sub; ++b )
                for ( int c = 0; c < sub; ++c )
                    for ( int i = 0; i < 8; ++i )
                        for ( int j = 0; j < 8; ++j )
                            for ( int k = 0; k < 8; ++k )
                            {
                                const Vec3 x( ( a + 0.5 + 0.5 * gx[i] ) / sub, ( b + 0.5 + 0.5 * gx[j] ) / sub,
                                              ( c + 0.5 + 0.5 * gx[k] ) / sub );
                                const double w = gw[i] * gw[j] * gw[k] / ( 8.0 * sub * sub * sub );
                                const Vec3 d = x - p;
                                const double r = norm( d );
                                g += ( w / ( r * r * r ) ) * d;
                                u += w / r;
                            }
        const auto f = grav.at( p );
        EXPECT_NEAR( norm( f.acceleration - g ) / norm( g ), 0.0, 1e-9 );
        EXPECT_NEAR( f.potential / u, 1.0, 1e-9 );
    }
    // Inside and outside: the acceleration is the gradient of the potential (central differences).
    for ( const Vec3& p : { Vec3( 0.3, 0.6, 0.45 ), Vec3( 1.3, -0.2, 0.7 ) } )
    {
        const double h = 1e-5;
        const auto f = grav.at( p );
        for ( int d = 0; d < 3; ++d )
        {
            Vec3 hp = p, hm = p;
            hp[d] += h;
            hm[d] -= h;
            EXPECT_NEAR( ( grav.at( hp ).potential - grav.at( hm ).potential ) / ( 2 * h ), f.acceleration[d], 1e-7 );
        }
    }
}

TEST( SurfaceSlopes, SpinningSphereFollowsTheAnalyticSlope )
{
    const double R = 400, rho = 2100;
    const TriangleMesh mesh = makeSuperellipsoidMesh( R, R, R, 2.0, 96, 48 );
    const auto still = computeSlopes( mesh, rho, 0.0 );
    EXPECT_LT( still.max_deg, 2.0 ); // only the facets' tilt against the radius
    const double period_h = 3.0;
    const auto s = computeSlopes( mesh, rho, period_h );
    const double w = 2 * units::pi / ( period_h * 3600 );
    const double g = 4.0 / 3.0 * units::pi * units::G * rho * R;
    double worst = 0;
    for ( std::size_t f = 0; f < mesh.facets.size(); ++f )
    {
        const Vec3 x = s.centroid[f];
        const double lat = std::asin( x.z / norm( x ) );
        // Radial gravity plus centrifugal w^2 R cos(lat) away from the axis:
        const double expected = std::atan2( w * w * R * std::cos( lat ) * std::abs( std::sin( lat ) ),
                                            g - w * w * R * std::cos( lat ) * std::cos( lat ) ) *
                                180.0 / units::pi;
        worst = std::max( worst, std::abs( s.slope_deg[f] - expected ) );
    }
    EXPECT_LT( worst, 2.0 ); // the same facet tilt as above
    EXPECT_GT( s.max_deg, 5.0 );
    const auto h = slopeHistogram( s, 5.0 );
    double sum = 0;
    for ( double v : h )
        sum += v;
    EXPECT_NEAR( sum, 1.0, 1e-12 );

    // Issue 15 item 15: every 8th facet only (--sample-facets) — the same values where evaluated,
    // NaN elsewhere, and area-weighted statistics within a fraction of a degree of the full map.
    SlopeOptions o;
    o.sample_facets = mesh.facets.size() / 8;
    const auto sampled = computeSlopes( mesh, rho, period_h, o );
    EXPECT_EQ( sampled.evaluated, ( mesh.facets.size() + 7 ) / 8 );
    EXPECT_EQ( sampled.slope_deg[8], s.slope_deg[8] );
    EXPECT_TRUE( std::isnan( sampled.slope_deg[1] ) );
    EXPECT_NEAR( sampled.mean_deg, s.mean_deg, 0.3 );
    EXPECT_NEAR( sampled.p90_deg, s.p90_deg, 0.5 );
    double sampled_sum = 0;
    for ( double v : slopeHistogram( sampled, 5.0 ) )
        sampled_sum += v;
    EXPECT_NEAR( sampled_sum, 1.0, 1e-12 );
}
