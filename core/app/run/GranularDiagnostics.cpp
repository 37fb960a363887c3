#include "GranularDiagnostics.hpp"

#include "RunParams.hpp"

#include "analysis/ShapeIO.hpp"
#include "analysis/VoronoiCells.hpp"
#include "core/Hdf5File.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>

namespace rubble
{
std::optional<TriangleMesh> pileShapeOf( const Config& c )
{
    const std::string file = InitialParams::fromConfig( c ).pile_file;
    if ( file.empty() )
        return std::nullopt;
    if ( !Hdf5File( file, Hdf5File::Mode::Read ).exists( "/shape/vertices" ) )
    {
        // Said, not silent: the packing fraction and the depths change with the boundary.
        if ( AnalysisParams::fromConfig( c ).enabled )
            std::fprintf( stderr,
                          "rubble: note: '%s' carries no shape model (/shape; a pile from rubble build does): the "
                          "Voronoi packing (eta_B) and the particles' depth use the sphere that holds all particles "
                          "as the body's boundary\n",
                          file.c_str() );
        return std::nullopt;
    }
    return readShapeGroup( file, "/shape" );
}

std::string resolutionWarning( double internal_particles, double rves )
{
    if ( internal_particles >= kMinInternalParticles && rves >= kMinRves )
        return "";
    char line[400];
    std::snprintf( line, sizeof line,
                   "too coarse to mean anything: %.0f internal particle(s) (deeper than the internal depth; at least "
                   "%.0f needed) and %.0f RVE(s) (at least %.0f needed): eta_B, T_c2, theta_max and phi of this "
                   "model are a few grains, not a packing; use more particles (build.target_particles)",
                   internal_particles, kMinInternalParticles, rves, kMinRves );
    return line;
}

std::string pileResolutionWarning( const std::vector<Vec3>& x, const std::vector<double>& radius,
                                   const TriangleMesh& shape, std::size_t rve_particles )
{
    double r_max = 0;
    for ( double r : radius )
        r_max = std::max( r_max, r );
    const VoronoiResult vor = voronoiCells( x, radius, &shape );
    std::size_t internal = 0;
    internalPackingFraction( vor, radius, 2.0 * r_max, internal );
    std::vector<std::uint8_t> take( x.size() );
    for ( std::size_t i = 0; i < x.size(); ++i )
        take[i] = vor.volume[i] > 0;
    const std::vector<int> group = partitionRves( x, take, rve_particles );
    int rves = 0;
    for ( int g : group )
        rves = std::max( rves, g + 1 );
    return resolutionWarning( double( internal ), double( rves ) );
}

GranularDiagnostics::GranularDiagnostics( const Config& c, std::optional<TriangleMesh> shape, const HostState& h )
    : _shape( std::move( shape ) )
{
    const AnalysisParams a = AnalysisParams::fromConfig( c );
    _rve_particles = a.rve_particles;
    _tessellation = a.tessellation;
    double r_max = 0;
    for ( Index i = 0; i < h.numOwned(); ++i )
        r_max = std::max( r_max, h.radius( i ) );
    _internal_depth = a.internal_depth_m > 0 ? a.internal_depth_m : 2.0 * r_max;
}

GranularRow GranularDiagnostics::compute( const HostState& h, const ForceField& forces, const SpinController* spin,
                                          GranularFields* fields ) const
{
    const auto t0 = std::chrono::steady_clock::now();
    GranularRow row;
    const Index n = h.numOwned();
    // Body frame: x_body = R^T (x - c), with the controller's centre and rotation (or the centre of
    // mass and no rotation).
    Vec3 c;
    std::array<double, 9> R{ 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    std::vector<std::uint8_t> member( n, 1 );
    if ( spin )
    {
        c = spin->centre();
        R = spin->bodyRotation();
        auto m = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), spin->members() );
        for ( Index i = 0; i < n; ++i )
            member[i] = m( i );
    }
    else
    {
        double mass = 0;
        for ( Index i = 0; i < n; ++i )
        {
            mass += h.mass( i );
            c += h.mass( i ) * Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) );
        }
        c *= 1.0 / mass;
    }
    std::vector<Vec3> xb( n );
    std::vector<double> radius( n );
    for ( Index i = 0; i < n; ++i )
    {
        const Vec3 d = Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) ) - c;
        xb[i] = Vec3( R[0] * d.x + R[3] * d.y + R[6] * d.z, R[1] * d.x + R[4] * d.y + R[7] * d.z,
                      R[2] * d.x + R[5] * d.y + R[8] * d.z );
        radius[i] = h.radius( i );
    }
    const VoronoiResult vor = voronoiCells( xb, radius, _shape ? &*_shape : nullptr, _tessellation );
    std::size_t internal = 0;
    row.eta_b = internalPackingFraction( vor, radius, _internal_depth, internal, member );
    row.internal = double( internal );
    row.voronoi_s = vor.seconds;

    // A state restored from a checkpoint and not stepped yet has no contact lists (a finished run
    // resumed): its coordination and stresses are unknown, not zero.
    const bool evaluated = !forces.hasContacts() || forces.contactsEvaluated( n );
    // Coordination over the main body.
    if ( forces.hasContacts() && evaluated )
    {
        auto count = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), forces.contactCount() );
        double members = 0, zero = 0, one = 0;
        for ( Index i = 0; i < n; ++i )
            if ( member[i] )
            {
                members += 1;
                zero += count( i ) == 0;
                one += count( i ) == 1;
            }
        row.zero_contact_fraction = members > 0 ? zero / members : NAN;
        row.one_contact_fraction = members > 0 ? one / members : NAN;
    }
    // Stresses (in the lab frame: the tensor's frame does not change s, p, theta).
    std::vector<PairForce> contacts = evaluated ? forces.pairForces() : std::vector<PairForce>();
    std::vector<Vec3> xl( n );
    for ( Index i = 0; i < n; ++i )
        xl[i] = Vec3( h.x( i, 0 ), h.x( i, 1 ), h.x( i, 2 ) );
    StressField st = granularStress( xl, radius, vor.volume, contacts, _rve_particles, member );
    row.rves = double( st.rves.size() );
    if ( !st.rves.empty() && evaluated )
    {
        row.s_max = st.s_max;
        row.p_max = st.p_max;
        row.theta_max_deg = st.rve_theta_max >= 0 ? st.theta_max_deg : NAN;
        row.antisymmetry_max = st.antisymmetry_max;
        row.rve_s_max = st.rve_s_max;
        row.rve_p_max = st.rve_p_max;
        row.rve_theta_max = st.rve_theta_max;
    }
    if ( fields )
    {
        fields->volume = vor.volume;
        fields->depth = vor.depth;
        fields->stress = std::move( st );
    }
    row.pass_s = std::chrono::duration<double>( std::chrono::steady_clock::now() - t0 ).count();
    return row;
}

// Per-particle and per-RVE analysis fields in a snapshot (/analysis, kAnalysisFields and the RVE
// tables; docs/file-formats.md).
void writeGranularFields( Hdf5File& f, const GranularFields& g, const HostState& host )
{
    const std::uint64_t n = g.volume.size();
    f.createGroup( "/analysis" );
    f.writeDataset( "/analysis/voronoi_volume", g.volume, { n } );
    // Local packing fraction v_i / V_i (0 without a cell), for colouring in ParaView.
    std::vector<double> packing( n );
    for ( std::size_t i = 0; i < n; ++i )
        packing[i] = localPackingFraction( host.radius( i ), g.volume[i] );
    f.writeDataset( "/analysis/packing_fraction", packing, { n } );
    f.writeDataset( "/analysis/depth", g.depth, { n } );
    std::vector<double> stress;
    for ( const auto& t : g.stress.particle )
        stress.insert( stress.end(), t.begin(), t.end() );
    f.writeDataset( "/analysis/stress", stress, { n, 9 } );
    std::vector<std::int32_t> rve( g.stress.rve.begin(), g.stress.rve.end() );
    f.writeDataset( "/analysis/rve", rve, { n } );
    // The mobilized friction angle of each particle's RVE (Eq. 20; NaN outside every RVE).
    std::vector<double> rve_theta( n, std::numeric_limits<double>::quiet_NaN() );
    for ( std::size_t i = 0; i < n; ++i )
        if ( rve[i] >= 0 )
            rve_theta[i] = g.stress.rves[rve[i]].theta_deg;
    f.writeDataset( "/analysis/rve_theta_deg", rve_theta, { n } );
    const std::uint64_t m = g.stress.rves.size();
    std::vector<double> centre, sigma, principal, p, s, theta, volume, count;
    for ( const auto& r : g.stress.rves )
    {
        centre.insert( centre.end(), { r.centre.x, r.centre.y, r.centre.z } );
        sigma.insert( sigma.end(), r.sigma.begin(), r.sigma.end() );
        principal.insert( principal.end(), r.principal.begin(), r.principal.end() );
        p.push_back( r.p );
        s.push_back( r.s );
        theta.push_back( r.theta_deg );
        volume.push_back( r.volume );
        count.push_back( double( r.particles ) );
    }
    f.createGroup( "/analysis/rves" );
    f.writeDataset( "/analysis/rves/centre", centre, { m, 3 } );
    f.writeDataset( "/analysis/rves/stress", sigma, { m, 9 } );
    f.writeDataset( "/analysis/rves/principal", principal, { m, 3 } );
    f.writeDataset( "/analysis/rves/pressure", p, { m } );
    f.writeDataset( "/analysis/rves/shear", s, { m } );
    f.writeDataset( "/analysis/rves/theta_deg", theta, { m } );
    f.writeDataset( "/analysis/rves/volume", volume, { m } );
    f.writeDataset( "/analysis/rves/particles", count, { m } );
}
} // namespace rubble
