#include "InitialConditions.hpp"

#include "RunParams.hpp"

#include "core/Error.hpp"
#include "core/Hdf5File.hpp"
#include "core/Units.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <unordered_map>

#include <unistd.h>

namespace rubble
{
std::vector<Vec3> placeInBall( const std::vector<double>& radii, double ball_radius, Random& rng, double max_fill )
{
    double r_max = 0, solid = 0;
    for ( double r : radii )
    {
        r_max = std::max( r_max, r );
        solid += r * r * r;
    }
    // Rejection sampling cannot fill much beyond this.
    const double fill = solid / std::pow( ball_radius, 3 );
    if ( ball_radius <= r_max || fill > max_fill )
        throw InputError( "initial cloud: " + std::to_string( radii.size() ) + " spheres (largest radius " +
                          std::to_string( r_max ) + " m) fill " + std::to_string( fill ) + " of a ball of radius " +
                          std::to_string( ball_radius ) + " m; accepted: at most " + std::to_string( max_fill ) +
                          " (use a larger cloud radius)" );
    std::vector<std::size_t> order( radii.size() );
    for ( std::size_t i = 0; i < order.size(); ++i )
        order[i] = i;
    std::stable_sort( order.begin(), order.end(), [&]( auto a, auto b ) { return radii[a] > radii[b]; } );
    // Hash grid of cell size 2 r_max: a sphere can only touch spheres in the 27 cells around it.
    const double cell = 2.0 * r_max;
    auto key = [&]( double x, double y, double z )
    {
        const auto ix = static_cast<std::int64_t>( std::floor( x / cell ) ) & 0x1fffff;
        const auto iy = static_cast<std::int64_t>( std::floor( y / cell ) ) & 0x1fffff;
        const auto iz = static_cast<std::int64_t>( std::floor( z / cell ) ) & 0x1fffff;
        return ( ix << 42 ) | ( iy << 21 ) | iz;
    };
    std::unordered_multimap<std::int64_t, std::size_t> grid;
    std::vector<Vec3> x( radii.size() );
    for ( std::size_t i : order )
    {
        const double r = radii[i], reach = ball_radius - r;
        for ( ;; )
        {
            const Vec3 c( rng.uniform( -reach, reach ), rng.uniform( -reach, reach ), rng.uniform( -reach, reach ) );
            if ( norm2( c ) > reach * reach )
                continue;
            bool free = true;
            for ( int dx = -1; dx <= 1 && free; ++dx )
                for ( int dy = -1; dy <= 1 && free; ++dy )
                    for ( int dz = -1; dz <= 1 && free; ++dz )
                    {
                        auto range = grid.equal_range( key( c.x + dx * cell, c.y + dy * cell, c.z + dz * cell ) );
                        for ( auto it = range.first; it != range.second && free; ++it )
                        {
                            const double s = radii[it->second] + r;
                            free = norm2( x[it->second] - c ) >= s * s;
                        }
                    }
            if ( !free )
                continue;
            x[i] = c;
            grid.emplace( key( c.x, c.y, c.z ), i );
            break;
        }
    }
    return x;
}

// A run needs ~2.5 KB per particle (docs/performance.md: 253 MB at 100,000 particles with output);
// refuse up front, with the figure, what this machine cannot hold (issue 15 item 6: 1e9 particles
// ended in an uncaught std::bad_alloc).
void checkMemoryFor( Index n, const std::string& key )
{
    constexpr double kBytesPerParticle = 2600.0;
    const double need = kBytesPerParticle * double( n );
    const long pages = ::sysconf( _SC_PHYS_PAGES ), page = ::sysconf( _SC_PAGE_SIZE );
    const double have = pages > 0 && page > 0 ? double( pages ) * double( page ) : 0.0;
    if ( have > 0 && need > have )
    {
        char msg[300];
        std::snprintf( msg, sizeof msg,
                       "%s = %lld particles need about %.4g GB (%.0f bytes each), more than this machine's %.3g GB "
                       "of memory: use fewer particles or a bigger machine",
                       key.c_str(), static_cast<long long>( n ), need / 1e9, kBytesPerParticle, have / 1e9 );
        throw InputError( msg );
    }
}

HostState makeCloud( const Config& config, Random& rng )
{
    const InitialParams ip = InitialParams::fromConfig( config );
    const auto n = static_cast<Index>( ip.n_particles );
    checkMemoryFor( n, config.sourceName() + ": initial.n_particles" );
    const double r = ip.particle_radius_m;
    const double m = ip.total_mass_kg / double( n );
    const double period_h = ip.spin_period_h;
    const double omega_z = period_h > 0 ? 2.0 * units::pi / ( period_h * units::hour_s ) : 0.0;
    const std::vector<Vec3> x = placeInBall( std::vector<double>( n, r ), ip.cloud_radius_m, rng );
    HostState p( n );
    for ( Index i = 0; i < n; ++i )
    {
        store3( p.x, i, x[i] );
        store3( p.v, i, Vec3( -omega_z * x[i].y, omega_z * x[i].x, 0.0 ) );
        store3( p.omega, i, Vec3( 0.0, 0.0, omega_z ) );
        store3( p.force, i, Vec3() );
        store3( p.torque, i, Vec3() );
        p.radius( i ) = r;
        p.mass( i ) = m;
        p.inertia( i ) = 0.4 * m * r * r;
        p.id( i ) = i;
        p.group( i ) = 0;
    }
    return p;
}

double scaleToBulkDensity( HostState& particles, const std::string& pile_file, double bulk_density,
                           const std::string& source )
{
    Hdf5File f( pile_file, Hdf5File::Mode::Read );
    if ( !f.hasAttribute( "/pile", "bulk_density_kg_m3" ) )
        throw InputError( source + ": initial.bulk_density_kg_m3 = " + std::to_string( bulk_density ) +
                          " needs a pile " +
                          "that records its bulk density (/pile bulk_density_kg_m3, written by rubble build); '" +
                          pile_file + "' has none (set initial.bulk_density_kg_m3 = 0 to keep its masses)" );
    const double rho_file = f.readAttribute<double>( "/pile", "bulk_density_kg_m3" );
    if ( !( rho_file > 0 ) || !std::isfinite( rho_file ) )
        throw InputError( "'" + pile_file + "': /pile bulk_density_kg_m3 = " + std::to_string( rho_file ) +
                          " is not a positive density" );
    const double s = bulk_density / rho_file;
    for ( Index i = 0; i < particles.numOwned(); ++i )
    {
        particles.mass( i ) *= s;
        particles.inertia( i ) *= s;
    }
    return s;
}

namespace
{
HostState readPile( const InitialParams& ip, const std::string& source )
{
    const std::string& path = ip.pile_file;
    HostState p = readParticleFile( path );
    const double rho = ip.bulk_density_kg_m3;
    if ( rho > 0 )
    {
        const double s = scaleToBulkDensity( p, path, rho, source );
        std::fprintf( stderr, "rubble: grain masses x %.9g: bulk density %.6g kg/m^3 (initial.bulk_density_kg_m3)\n", s,
                      rho );
    }
    return p;
}
} // namespace

HostState makeInitialState( const Config& config, Random& rng )
{
    const InitialParams ip = InitialParams::fromConfig( config );
    if ( ip.kind == "build" )
    {
        const std::string& path = ip.pile_file;
        if ( !std::filesystem::exists( path ) )
            throw InputError( config.sourceName() + ": initial.kind = \"build\" but the pile build.output = '" + path +
                              "' does not exist (rubble run builds it first; or run rubble build)" );
        return readPile( ip, config.sourceName() );
    }
    if ( ip.kind == "file" )
    {
        const std::string& path = ip.pile_file;
        if ( path.empty() )
            throw InputError( config.sourceName() + ": initial.kind = \"file\" needs initial.file (an HDF5 snapshot)" );
        return readPile( ip, config.sourceName() );
    }
    if ( ip.bulk_density_kg_m3 > 0 )
        throw InputError( config.sourceName() + ": initial.bulk_density_kg_m3 scales the masses of a pile; " +
                          "initial.kind = \"cloud\" has none (set its mass with initial.total_mass_kg)" );
    return makeCloud( config, rng );
}
} // namespace rubble
