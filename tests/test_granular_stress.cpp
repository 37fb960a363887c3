// The granular diagnostics of a spin-up: Voronoi packing of lattices, principal axes, and the
// tensor virial theorem for the granular stress of a settled pile, at rest and spinning, and its
// interior pressure against the continuum solutions.
#include "analysis/DidymosModel.hpp"
#include "analysis/GranularStress.hpp"
#include "analysis/PrincipalAxes.hpp"
#include "analysis/ShapeIO.hpp"
#include "analysis/VoronoiCells.hpp"
#include "core/Error.hpp"
#include "core/Hdf5File.hpp"
#include "core/Units.hpp"
#include "core/app/pile/HcpLattice.hpp"
#include "core/app/pile/PileBuilder.hpp"
#include "core/app/run/RunDriver.hpp"
#include "core/app/run/SpinLimits.hpp"
#include "core/app/run/SpinPath.hpp"

#include "SpinRig.hpp"
#include "TestHelpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace rubble;
using namespace rubble::test;

TEST( VoronoiCells, LatticePackingFractionsAreExact )
{
    // HCP: each interior cell is a trapezo-rhombic dodecahedron of volume 4 sqrt(2) r^3.
    const SpherePacking hcp = hcpBall( 1.0, 0.0, 12.0 );
    const VoronoiResult v = voronoiCells( hcp.centre, hcp.radius, nullptr );
    std::size_t n = 0;
    const double eta = internalPackingFraction( v, hcp.radius, 4.0, n );
    EXPECT_GT( n, 500u );
    EXPECT_NEAR( eta, units::pi / ( 3 * std::sqrt( 2.0 ) ), 1e-6 );
    // Simple cubic: cubes of side 2 r, pi/6.
    std::vector<Vec3> sc;
    for ( int i = -8; i <= 8; ++i )
        for ( int j = -8; j <= 8; ++j )
            for ( int k = -8; k <= 8; ++k )
                if ( i * i + j * j + k * k <= 64 )
                    sc.emplace_back( 2.0 * i, 2.0 * j, 2.0 * k );
    const std::vector<double> r( sc.size(), 1.0 );
    const VoronoiResult vs = voronoiCells( sc, r, nullptr );
    EXPECT_NEAR( internalPackingFraction( vs, r, 4.0, n ), units::pi / 6, 1e-6 );
    EXPECT_GT( n, 500u );
}

// A cubic lattice of boulders (radius a/2, touching along the edges) with a small sphere in every
// cube's centre: the plain cells are the body-centred lattice's truncated octahedra, a^3/2 each
// whatever the radii, so a boulder's eta is pi/3 > 1; radical cells share the same a^3 per pair
// with each sphere inside its own cell.
TEST( VoronoiCells, RadicalCellsHoldTheirSpheresInAMixture )
{
    const double a = 2.0;
    for ( double r_small : { 1.0, 0.4 } )
    {
        std::vector<Vec3> x;
        std::vector<double> r;
        for ( int i = -7; i <= 7; ++i )
            for ( int j = -7; j <= 7; ++j )
                for ( int k = -7; k <= 7; ++k )
                    if ( i * i + j * j + k * k <= 49 )
                    {
                        x.emplace_back( a * i, a * j, a * k );
                        r.push_back( 0.5 * a );
                        x.emplace_back( a * ( i + 0.5 ), a * ( j + 0.5 ), a * ( k + 0.5 ) );
                        r.push_back( r_small );
                    }
        const VoronoiResult plain = voronoiCells( x, r, nullptr, Tessellation::plain );
        const VoronoiResult radical = voronoiCells( x, r, nullptr, Tessellation::radical );
        std::size_t interior = 0;
        for ( std::size_t i = 0; i + 1 < x.size(); i += 2 )
        {
            if ( plain.depth[i] < 4 * a || plain.depth[i + 1] < 4 * a )
                continue;
            ++interior;
            EXPECT_NEAR( plain.volume[i], 0.5 * a * a * a, 1e-9 );
            EXPECT_NEAR( radical.volume[i] + radical.volume[i + 1], a * a * a, 1e-9 ); // the same space per pair
            if ( r_small == 0.5 * a )                                                  // equal radii: the same cells
                EXPECT_NEAR( radical.volume[i], plain.volume[i], 1e-9 );
            else
            {
                EXPECT_NEAR( localPackingFraction( r[i], plain.volume[i] ), units::pi / 3, 1e-9 ); // > 1
                EXPECT_LT( localPackingFraction( r[i], radical.volume[i] ), 1.0 );
                EXPECT_LT( localPackingFraction( r[i + 1], radical.volume[i + 1] ), 1.0 );
                EXPECT_GT( radical.volume[i], plain.volume[i] );
            }
        }
        EXPECT_GT( interior, 150u ) << r_small;
    }
}

TEST( PrincipalAxes, RotatedParticleEllipsoid )
{
    const double a = 300, b = 200, c = 100, r = 5;
    // An ellipsoid of spheres on a cubic grid, rotated by 30 deg about z then 20 deg about x.
    const double cz = std::cos( 0.5236 ), sz = std::sin( 0.5236 ), cx = std::cos( 0.349 ), sx = std::sin( 0.349 );
    std::vector<Vec3> pts;
    for ( double x = -a; x <= a; x += 2 * r )
        for ( double y = -b; y <= b; y += 2 * r )
            for ( double z = -c; z <= c; z += 2 * r )
                if ( x * x / ( a * a ) + y * y / ( b * b ) + z * z / ( c * c ) <= 1.0 )
                {
                    const Vec3 p1( cz * x - sz * y, sz * x + cz * y, z );
                    pts.emplace_back( p1.x, cx * p1.y - sx * p1.z, sx * p1.y + cx * p1.z );
                }
    HostState h( pts.size() );
    for ( Index i = 0; i < pts.size(); ++i )
    {
        store3( h.x, i, pts[i] + Vec3( 1000, -50, 20 ) );
        h.radius( i ) = r;
        h.mass( i ) = 1.0;
        h.inertia( i ) = 0.4 * r * r;
    }
    const PrincipalAxes ax = computePrincipalAxes( h );
    EXPECT_NEAR( ax.extent[0], 2 * a + 2 * r, 2 * r );
    EXPECT_NEAR( ax.ratioBA(), b / a, 0.02 );
    EXPECT_NEAR( ax.ratioCA(), c / a, 0.02 );
    // The long axis is the rotated x axis.
    const Vec3 ex( cz, sz * cx, sz * sx );
    const Vec3 found( ax.axes[0][0], ax.axes[0][1], ax.axes[0][2] );
    EXPECT_NEAR( std::abs( dot( ex, found ) ), 1.0, 1e-6 );
}

TEST( GranularStress, TensorVirialOfASettledPileAtRestAndSpinning )
{
    const std::string pile = smallPile();
    for ( double period_h : { 0.0, 3.0 } )
    {
        const std::string dir = spinDir( period_h > 0 ? "virial_spin" : "virial_rest" );
        Config c = spinRun( dir, pile );
        c.set( "spin.enabled=" + std::string( period_h > 0 ? "true" : "false" ) );
        if ( period_h > 0 )
        {
            c.set( "spin.period_start_h=3" );
            c.set( "spin.period_inter_h=3" );
            c.set( "spin.period_final_h=3" );
        }
        c.set( "run.t_end_s=12000" ); // ~4.5 dynamical times: settled
        c.set( "output.snapshot_interval_s=0" );
        RunOptions o;
        o.quiet = true;
        const RunSummary s = runSimulation( c, o );
        const SnapshotData snap = readSnapshot( s.last_checkpoint, true );
        const HostState& h = snap.particles;
        const Index n = h.numOwned();
        // Contact forces of the last step: total force minus gravity (direct sum, as in the run).
        std::vector<Vec3> x( n );
        Vec3 com;
        double mass = 0;
        for ( Index i = 0; i < n; ++i )
        {
            x[i] = Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) );
            com += h.mass( i ) * x[i];
            mass += h.mass( i );
        }
        com *= 1.0 / mass;
        double W_grav[9] = {}, W_cf[9] = {}, W_contact[9] = {}, W_kin[9] = {};
        const double w = period_h > 0 ? 2 * units::pi / ( period_h * 3600 ) : 0.0;
        for ( Index i = 0; i < n; ++i )
        {
            Vec3 g;
            for ( Index j = 0; j < n; ++j )
            {
                if ( j == i )
                    continue;
                const Vec3 d = x[j] - x[i];
                const double r = norm( d );
                const double soft = std::min( h.radius( i ), h.radius( j ) );
                const double rr = std::max( r, soft ); // SPEC softening of overlapping pairs
                g += ( units::G * h.mass( j ) / ( rr * rr * rr ) ) * d;
            }
            const Vec3 F = Vec3( h.force( i, 0 ), h.force( i, 1 ), h.force( i, 2 ) );
            const Vec3 Fg = h.mass( i ) * g, Fc = F - Fg;
            const Vec3 ri = x[i] - com;
            const Vec3 acf = w * w * Vec3( ri.x, ri.y, 0.0 ); // centrifugal, spin about z
            const Vec3 v = Vec3( h.v( i, 0 ), h.v( i, 1 ), h.v( i, 2 ) );
            const Vec3 vrel = v - cross( Vec3( 0, 0, w ), ri );
            for ( int a = 0; a < 3; ++a )
                for ( int b = 0; b < 3; ++b )
                {
                    W_grav[3 * a + b] += ri[a] * Fg[b];
                    W_cf[3 * a + b] += ri[a] * h.mass( i ) * acf[b];
                    W_contact[3 * a + b] += -ri[a] * Fc[b]; // = sum_i V_i sigma_i (Eqs. 15-16 summed)
                    W_kin[3 * a + b] += h.mass( i ) * vrel[a] * vrel[b];
                }
        }
        // The stress code's own sum, sum_i V_i sigma_i (Eqs. 15-16 over all particles), from the
        // per-particle fields of the last snapshot (written at the same step).
        Hdf5File f( s.last_snapshot, Hdf5File::Mode::Read );
        const auto sigma = f.readDataset<double>( "/analysis/stress" );
        const auto volume = f.readDataset<double>( "/analysis/voronoi_volume" );
        double W_stress[9] = {};
        std::size_t without_cell = 0;
        for ( Index i = 0; i < n; ++i )
        {
            without_cell += volume[i] <= 0;
            for ( int k = 0; k < 9; ++k )
                W_stress[k] += volume[i] * sigma[9 * i + k];
        }
        EXPECT_EQ( without_cell, 0u );
        double scale = 0, diff = 0, resid = 0, kin = 0;
        for ( int k = 0; k < 9; ++k )
        {
            scale = std::max( scale, std::abs( W_grav[k] ) );
            diff = std::max( diff, std::abs( W_stress[k] - W_grav[k] - W_cf[k] ) );
            // The residual: sum r_i (x) m_i a_i (what is not in equilibrium), from the forces.
            resid = std::max( resid, std::abs( W_contact[k] - W_grav[k] - W_cf[k] ) );
            kin = std::max( kin, std::abs( W_kin[k] ) );
        }
        std::printf( "T = %g h: |sum V sigma - (W_grav + W_centrifugal)| / |W_grav| = %.3g; measured residual "
                     "|sum x (x) m a| / |W_grav| = %.3g, kinetic |sum m v v| / |W_grav| = %.3g\n",
                     period_h, diff / scale, resid / scale, kin / scale );
        EXPECT_LT( diff / scale, 2.0 * resid / scale + 1e-6 );
        EXPECT_LT( resid / scale, 1e-3 ); // the pile has settled
        // Compression is negative: the trace of the contact virial is negative.
        EXPECT_LT( W_stress[0] + W_stress[4] + W_stress[8], 0.0 );
        const auto theta = column( dir, "theta_max_deg" );
        EXPECT_GT( theta.back(), 0.0 );
        EXPECT_LT( theta.back(), 90.0 );
    }
}

TEST( GranularStress, InteriorPressureOfASettledSphereAgainstContinuumSolutions )
{
    // A sphere of R = 400 m at 2100 kg/m^3, HCP, settled at rest with the nominal material.
    const std::string dir = spinDir( "sphere" );
    const double R = 400.0, rho = 2100.0, nu = 0.25;
    writeObj( dir + "/sphere.obj", makeSuperellipsoidMesh( R, R, R, 2.0, 96, 48 ), "sphere for test_spin" );
    Config b;
    b.set( "build.packing=hcp" );
    b.set( "build.shape_file=" + dir + "/sphere.obj" );
    b.set( "build.shape_units=m" );
    b.set( "build.target_particles=2000" );
    b.set( "build.output=" + dir + "/pile.h5" );
    const std::string pile = buildPile( b, true ).output;
    Config c = spinRun( dir + "/run", pile );
    c.set( "spin.enabled=false" );
    c.set( "gravity.method=tree" ); // 2000 particles: O(N^2) every step would dominate the test
    c.set( "gravity.refresh_steps=5" );
    c.set( "run.t_end_s=8000" ); // 3 dynamical times 1/sqrt(G rho)
    RunOptions o;
    o.quiet = true;
    const RunSummary s = runSimulation( c, o );
    Hdf5File f( s.last_snapshot, Hdf5File::Mode::Read );
    const auto sigma = f.readDataset<double>( "/analysis/stress" );
    const auto volume = f.readDataset<double>( "/analysis/voronoi_volume" );
    const auto x = f.readDataset<double>( "/particles/position" );
    const auto m = f.readDataset<double>( "/particles/mass" );
    // Volume-weighted mean pressure -tr(sigma)/3 in shells, against
    //   hydrostatic  p = (2 pi / 3) G rho^2 (R^2 - r^2)
    //   elastic      p = rho g R [(9 - 3 nu) - (5 + 5 nu) r^2/R^2] / (30 (1 - nu)), g = (4 pi / 3) G rho R
    // (uniform self-gravitating elastic sphere; Love 1944, Sec. 176).
    Vec3 com;
    double mass = 0;
    for ( std::size_t i = 0; i < m.size(); ++i )
    {
        com += m[i] * Vec3( x[3 * i], x[3 * i + 1], x[3 * i + 2] );
        mass += m[i];
    }
    com *= 1.0 / mass;
    const double g = 4.0 / 3.0 * units::pi * units::G * rho * R;
    double inner_p = 0, inner_v = 0, inner_h = 0, inner_e = 0;
    for ( std::size_t i = 0; i < m.size(); ++i )
    {
        const double r = norm( Vec3( x[3 * i], x[3 * i + 1], x[3 * i + 2] ) - com );
        if ( r > 0.5 * R || volume[i] <= 0 )
            continue;
        const double p = -( sigma[9 * i] + sigma[9 * i + 4] + sigma[9 * i + 8] ) / 3.0;
        inner_p += volume[i] * p;
        inner_h += volume[i] * 2.0 * units::pi / 3.0 * units::G * rho * rho * ( R * R - r * r );
        inner_e +=
            volume[i] * rho * g * R * ( ( 9 - 3 * nu ) - ( 5 + 5 * nu ) * r * r / ( R * R ) ) / ( 30 * ( 1 - nu ) );
        inner_v += volume[i];
    }
    const double measured = inner_p / inner_v, hydro = inner_h / inner_v, elastic = inner_e / inner_v;
    std::printf( "settled HCP sphere, r < R/2: mean pressure %.4g Pa; hydrostatic %.4g Pa (ratio %.3f), elastic "
                 "(nu = 0.25) %.4g Pa (ratio %.3f)\n",
                 measured, hydro, measured / hydro, elastic, measured / hydro * hydro / elastic );
    // A frictional pile carries part of its weight by shear (arching), so it sits between the
    // fluid (no shear strength) and the elastic solid. Measured: 0.84 x hydrostatic, 1.09 x
    // elastic (docs/spinup.md). Margins: 10% for the discreteness of 2000 spheres.
    EXPECT_GT( measured, 0.9 * elastic );
    EXPECT_LT( measured, 1.1 * hydro );
}
