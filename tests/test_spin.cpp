// Spin-up runs and their diagnostics: the spin path, the spin controller (period held, disruption
// detected, restart bitwise), Voronoi packing of lattices, principal axes, and the tensor virial
// theorem for the granular stress of a settled pile, at rest and spinning.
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

#include "TestHelpers.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace rubble;
namespace fs = std::filesystem;

namespace
{
std::string freshDir( const std::string& name ) { return test::freshDir( "spin_" + name ); }

// A small HCP pile of the embedded Didymos-like shape (~400 spheres), built once.
std::string smallPile()
{
    static std::string path;
    if ( path.empty() )
    {
        const std::string dir = freshDir( "pile" );
        Config c;
        c.set( "build.packing=hcp" );
        c.set( "build.target_particles=400" );
        c.set( "build.output=" + dir + "/pile.h5" );
        path = buildPile( c, true ).output;
    }
    return path;
}

Config spinRun( const std::string& dir, const std::string& pile )
{
    Config c;
    c.set( "initial.kind=file" );
    c.set( "initial.file=" + pile );
    c.set( "gravity.method=direct" );
    c.set( "contact.stiffness_load=static" );
    c.set( "spin.enabled=true" );
    c.set( "output.dir=" + dir );
    c.set( "output.snapshot_interval_s=0" );
    c.set( "output.checkpoint_interval_s=0" );
    c.set( "output.diagnostics_interval_s=200" );
    c.set( "analysis.interval_s=0" ); // every row
    return c;
}

std::vector<double> column( const std::string& dir, const char* name )
{
    return Hdf5File( dir + "/diagnostics.h5", Hdf5File::Mode::Read )
        .readDataset<double>( std::string( "/diagnostics/" ) + name );
}

// Independent of the controller: w = I^-1 L of all particles about their centre of mass.
Vec3 bodyOmega( const HostState& h )
{
    double m = 0;
    Vec3 c, p;
    for ( Index i = 0; i < h.numOwned(); ++i )
    {
        m += h.mass( i );
        c += h.mass( i ) * Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) );
        p += h.mass( i ) * Vec3( h.v( i, 0 ), h.v( i, 1 ), h.v( i, 2 ) );
    }
    c *= 1.0 / m;
    const Vec3 vc = ( 1.0 / m ) * p;
    double I[3][3] = {};
    Vec3 L;
    for ( Index i = 0; i < h.numOwned(); ++i )
    {
        const Vec3 r = Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) ) - c;
        const Vec3 v = Vec3( h.v( i, 0 ), h.v( i, 1 ), h.v( i, 2 ) ) - vc;
        L += h.mass( i ) * cross( r, v ) + h.inertia( i ) * Vec3( h.omega( i, 0 ), h.omega( i, 1 ), h.omega( i, 2 ) );
        for ( int a = 0; a < 3; ++a )
            for ( int b = 0; b < 3; ++b )
                I[a][b] +=
                    h.mass( i ) * ( ( a == b ? norm2( r ) : 0.0 ) - r[a] * r[b] ) + ( a == b ? h.inertia( i ) : 0.0 );
    }
    // Solve I w = L by Cramer's rule.
    auto det = []( double M[3][3] )
    {
        return M[0][0] * ( M[1][1] * M[2][2] - M[1][2] * M[2][1] ) -
               M[0][1] * ( M[1][0] * M[2][2] - M[1][2] * M[2][0] ) +
               M[0][2] * ( M[1][0] * M[2][1] - M[1][1] * M[2][0] );
    };
    const double d = det( I );
    Vec3 w;
    for ( int k = 0; k < 3; ++k )
    {
        double M[3][3];
        for ( int a = 0; a < 3; ++a )
            for ( int b = 0; b < 3; ++b )
                M[a][b] = b == k ? L[a] : I[a][b];
        w[k] = det( M ) / d;
    }
    return w;
}
} // namespace

TEST( SpinPath, Table5PathOne )
{
    const SpinPath p( SpinPath::ThreePhase{} );
    EXPECT_DOUBLE_EQ( p.periodHours( 0 ), 5.0 );
    EXPECT_DOUBLE_EQ( p.periodHours( 700 ), 5.0 );
    EXPECT_DOUBLE_EQ( p.periodHours( 700 + 3500 ), 4.0 ); // linear in T
    EXPECT_DOUBLE_EQ( p.periodHours( 7700 ), 3.0 );
    // Six stages of 47500 s, five rests of 7000 s; T falls by 0.74/6 h per stage.
    const double step = ( 3.0 - 2.26 ) / 6.0;
    EXPECT_NEAR( p.periodHours( 7700 + 47500 ), 3.0 - step, 1e-12 );
    EXPECT_NEAR( p.periodHours( 7700 + 47500 + 7000 ), 3.0 - step, 1e-12 ); // a rest
    EXPECT_NEAR( p.periodHours( 7700 + 2 * 47500 + 7000 ), 3.0 - 2 * step, 1e-12 );
    EXPECT_NEAR( p.endOfSpinUp(), 7700 + 320000, 1e-9 );
    EXPECT_NEAR( p.periodHours( 1e6 ), 2.26, 1e-12 );
    const SpinPath t( { 0, 100, 200 }, { 4, 3, 3 }, "test" );
    EXPECT_DOUBLE_EQ( t.periodHours( 50 ), 3.5 );
    EXPECT_DOUBLE_EQ( t.omega( 300 ), 2 * units::pi / ( 3 * 3600 ) );
    EXPECT_THROW( SpinPath( { 0, 0 }, { 4, 3 }, "bad" ), InputError );
}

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

TEST( SpinController, HoldsThePeriodOnThePathAndRestartsBitwise )
{
    const std::string pile = smallPile();
    const auto straight = freshDir( "straight" ), split = freshDir( "split" );
    auto config = [&]( const std::string& dir )
    {
        Config c = spinRun( dir, pile );
        c.set( "spin.period_start_h=5" );
        c.set( "spin.period_inter_h=3.5" );
        c.set( "spin.period_final_h=3" );
        c.set( "spin.time_start_s=500" );
        c.set( "spin.time_inter_s=1500" );
        c.set( "spin.time_final_s=3000" );
        c.set( "spin.rests=1" );
        c.set( "spin.rest_s=500" );
        c.set( "run.t_end_s=4000" );
        c.set( "output.checkpoint_interval_s=1000" );
        return c;
    };
    RunOptions o;
    o.quiet = true;
    const RunSummary full = runSimulation( config( straight ), o );
    // Held on the path: the body's own w = I^-1 L (computed here from the particles) against the
    // path, at the end of the run (mid-stage, T changing).
    const SnapshotData end = readSnapshot( full.last_snapshot );
    const SpinPath path = SpinPath::fromConfig( config( straight ) );
    const Vec3 w = bodyOmega( end.particles );
    EXPECT_NEAR( norm( w ) / path.omega( end.meta.time_s ), 1.0, 1e-4 );
    EXPECT_GT( w.z / norm( w ), 0.999 ); // about the largest-moment axis (z)
    const auto disrupted = column( straight, "disrupted" );
    EXPECT_EQ( disrupted.back(), 0.0 );
    const auto eta = column( straight, "eta_b" );
    EXPECT_GT( eta.back(), 0.6 );

    Config first = config( split );
    first.set( "run.max_steps=2345" );
    runSimulation( first, o );
    RunOptions resume = o;
    resume.resume_latest = true;
    const RunSummary rest = runSimulation( config( split ), resume );
    ASSERT_EQ( rest.final_step, full.final_step );
    const SnapshotData a = readSnapshot( full.last_checkpoint, true ), b = readSnapshot( rest.last_checkpoint, true );
    for ( Index i = 0; i < a.particles.numOwned(); ++i )
        for ( int d = 0; d < 3; ++d )
        {
            ASSERT_EQ( a.particles.x( i, d ), b.particles.x( i, d ) );
            ASSERT_EQ( a.particles.v( i, d ), b.particles.v( i, d ) );
            ASSERT_EQ( a.particles.omega( i, d ), b.particles.omega( i, d ) );
        }
    EXPECT_TRUE( a.checkpoint == b.checkpoint );
}

TEST( SpinController, FrictionlessPileSpunTooFastIsDetectedAsDisrupted )
{
    const std::string dir = freshDir( "disrupt" );
    Config c = spinRun( dir, smallPile() );
    c.set( "contact.mu_s=0" );
    c.set( "contact.mu_t=0" );
    c.set( "contact.mu_r=0" );
    c.set( "spin.period_start_h=4" );
    c.set( "spin.period_inter_h=2" );
    c.set( "spin.period_final_h=1.2" ); // far beyond the 2.3 h at which a fluid body of 2100 kg/m^3 sheds
    c.set( "spin.time_start_s=200" );
    c.set( "spin.time_inter_s=1000" );
    c.set( "spin.time_final_s=2000" );
    c.set( "spin.rests=0" );
    c.set( "spin.stop_after_disruption_s=400" );
    c.set( "run.t_end_s=8000" );
    RunOptions o;
    o.quiet = true;
    const RunSummary s = runSimulation( c, o );
    const auto disrupted = column( dir, "disrupted" );
    EXPECT_EQ( disrupted.back(), 1.0 );
    EXPECT_LT( s.final_time_s, 8000.0 ); // stopped after the disruption
    // Once free, the body spins down as it spreads: its period is above the path's.
    const auto measured = column( dir, "spin_period_h" ), target = column( dir, "spin_period_target_h" );
    EXPECT_GT( measured.back(), target.back() );
}

// One particle that leaves the pile is shedding, not a global disruption (the ~2k HCP ladder pile:
// its tip sphere lifted off at 2.39 h, the whole system's b/a fell 0.99 -> 0.89 and the run stopped
// holding the spin of an intact body). The disruption test looks at the main body's axis ratios;
// the diagnostics' b/a (the paper's, shed particles included) still shows the escape.
TEST( SpinController, OneEscapingParticleIsNotAGlobalDisruption )
{
    const std::string dir = freshDir( "one_escapes" );
    SnapshotData original = readSnapshot( smallPile(), false );
    HostState& h = original.particles;
    double m = 0;
    Vec3 c;
    for ( Index i = 0; i < h.numOwned(); ++i )
    {
        m += h.mass( i );
        c += h.mass( i ) * Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) );
    }
    c = ( 1.0 / m ) * c;
    Index far = 0;
    double r_far = 0;
    for ( Index i = 0; i < h.numOwned(); ++i )
    {
        const double r = norm( Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) ) - c );
        if ( r > r_far )
        {
            r_far = r;
            far = i;
        }
    }
    // Launched radially at twice the escape speed.
    const Vec3 out = ( 1.0 / r_far ) * ( Vec3( h.x( far, 0 ), h.x( far, 1 ), h.x( far, 2 ) ) - c );
    const double v = 2.0 * std::sqrt( 2.0 * units::G * m / r_far );
    for ( int d = 0; d < 3; ++d )
        h.v( far, d ) = v * out[d];
    const std::string pile = dir + "/pile.h5";
    // With the pile's configuration and its shape (the analysis bounds the Voronoi cells by it).
    const TriangleMesh shape = readShapeGroup( smallPile(), "/shape" );
    writeSnapshot( pile, h, original.meta, nullptr, [&]( Hdf5File& f ) { writeShapeGroup( f, "/shape", shape ); } );
    Config cfg = spinRun( dir + "/run", pile );
    cfg.set( "run.t_end_s=3000" );
    RunOptions o;
    o.quiet = true;
    runSimulation( cfg, o );
    const auto ba = column( dir + "/run", "b_over_a" );
    double lowest = ba.front();
    for ( double x : ba )
        lowest = std::min( lowest, x );
    ASSERT_LT( lowest, ba.front() - 0.1 ) << "the escape must show in the whole system's b/a";
    EXPECT_EQ( column( dir + "/run", "disrupted" ).back(), 0.0 );
}

TEST( GranularStress, TensorVirialOfASettledPileAtRestAndSpinning )
{
    const std::string pile = smallPile();
    for ( double period_h : { 0.0, 3.0 } )
    {
        const std::string dir = freshDir( period_h > 0 ? "virial_spin" : "virial_rest" );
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
    const std::string dir = freshDir( "sphere" );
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

TEST( SpinController, BranchCheckpointsStartHoldRuns )
{
    const std::string pile = smallPile();
    const auto spin = freshDir( "branch" ), hold = freshDir( "hold" );
    Config c = spinRun( spin, pile );
    c.set( "spin.period_start_h=4" );
    c.set( "spin.period_inter_h=3" );
    c.set( "spin.period_final_h=2.9" );
    c.set( "spin.time_start_s=200" );
    c.set( "spin.time_inter_s=800" );
    c.set( "spin.time_final_s=1000" );
    c.set( "spin.rests=0" );
    c.set( "spin.branch_period_min_h=2.9" );
    c.set( "spin.branch_period_max_h=2.98" );
    c.set( "run.t_end_s=2200" );
    RunOptions o;
    o.quiet = true;
    runSimulation( c, o );
    // One branch per 0.01 h mark in the window, each at the step where the path crossed it.
    const SpinPath path = SpinPath::fromConfig( c );
    for ( const char* mark : { "2.9800", "2.9500", "2.9000" } )
    {
        const std::string f = spin + "/branch_T" + mark + "h.h5";
        ASSERT_TRUE( fs::exists( f ) ) << f;
        const SnapshotData b = readSnapshot( f, true );
        const double T = path.periodHours( b.meta.time_s );
        EXPECT_LE( T, std::stod( mark ) + 1e-12 );
        EXPECT_GT( T, std::stod( mark ) - 2e-4 ); // within one step's change (1.65 s x 1e-4 h/s)
    }
    EXPECT_FALSE( fs::exists( spin + "/branch_T3.0000h.h5" ) ); // outside the window
    // A hold run from the 2.95 h branch: the period stays there.
    const SnapshotData b = readSnapshot( spin + "/branch_T2.9500h.h5", true );
    Config h = c;
    h.set( "output.dir=" + hold );
    h.set( "spin.branch_period_max_h=0" );
    char t_hold[64];
    std::snprintf( t_hold, sizeof t_hold, "%.17g", b.meta.time_s );
    h.set( std::string( "spin.hold_from_s=" ) + t_hold );
    h.set( "run.t_end_s=" + std::to_string( b.meta.time_s + 1000 ) );
    RunOptions r = o;
    r.restart_path = spin + "/branch_T2.9500h.h5";
    const RunSummary s = runSimulation( h, r );
    EXPECT_GT( s.steps, 0u );
    const auto t = column( hold, "time_s" ), T = column( hold, "spin_period_target_h" );
    const double T_hold = path.periodHours( b.meta.time_s );
    for ( std::size_t k = 0; k < t.size(); ++k )
        if ( t[k] > b.meta.time_s )
        {
            EXPECT_DOUBLE_EQ( T[k], T_hold );
        }
    const SnapshotData end = readSnapshot( s.last_snapshot );
    EXPECT_NEAR( norm( bodyOmega( end.particles ) ) / ( 2 * units::pi / ( T_hold * 3600 ) ), 1.0, 1e-4 );
    EXPECT_NE( spinLimitsReport( hold + "/diagnostics.h5", h ).find( "creep test over the hold" ), std::string::npos );
}

TEST( SpinController, AFinishedSpinUpResumedEndsCleanlyWithItsFiles )
{
    // Issue 15 item 1: `--resume` of a finished run (newest checkpoint at t_end, analysis on) went
    // through the analysis of a restored state without contact lists and crashed (signal 11), so a
    // study hold killed between its last checkpoint and job.done failed on every rerun.
    const std::string pile = smallPile();
    const auto dir = freshDir( "resume_finished" );
    Config c = spinRun( dir, pile );
    c.set( "run.t_end_s=600" );
    RunOptions o;
    o.quiet = true;
    const RunSummary first = runSimulation( c, o );
    RunOptions again = o;
    again.resume_latest = true;
    const auto rows = column( dir, "time_s" ).size();
    const RunSummary second = runSimulation( c, again );
    EXPECT_EQ( second.steps, 0u );
    EXPECT_EQ( second.final_step, first.final_step );
    EXPECT_EQ( second.last_snapshot, first.last_snapshot );
    EXPECT_EQ( column( dir, "time_s" ).size(), rows );
    // Without its final snapshot the resumed run writes one; the analysis of a state that has not
    // been stepped leaves the contact-based fields unknown (NaN), never made up.
    fs::remove( first.last_snapshot );
    const RunSummary third = runSimulation( c, again );
    EXPECT_EQ( third.steps, 0u );
    EXPECT_TRUE( fs::exists( first.last_snapshot ) );
}
