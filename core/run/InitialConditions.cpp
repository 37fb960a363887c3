#include "InitialConditions.hpp"

#include "core/Error.hpp"
#include "core/Units.hpp"

#include <cmath>
#include <unordered_map>

namespace rubble
{
HostState makeCloud( const Config& config, Random& rng )
{
    const auto n = static_cast<Index>( config.getInt( "initial.n_particles" ) );
    const double r = config.getFloat( "initial.particle_radius_m" );
    const double big_r = config.getFloat( "initial.cloud_radius_m" );
    const double m = config.getFloat( "initial.total_mass_kg" ) / double( n );
    const double period_h = config.getFloat( "initial.spin_period_h" );
    const double omega_z = period_h > 0 ? 2.0 * units::pi / ( period_h * units::hour_s ) : 0.0;
    // Random close packing is ~0.64; refuse clouds that rejection sampling cannot fill.
    const double fill = double( n ) * std::pow( r / big_r, 3 );
    if ( big_r <= r || fill > 0.3 )
        throw InputError( "initial cloud: " + std::to_string( n ) + " spheres of radius " + std::to_string( r ) +
                          " m fill " + std::to_string( fill ) + " of a ball of radius " + std::to_string( big_r ) +
                          " m; accepted: at most 0.3 (increase initial.cloud_radius_m)" );
    HostState p( n );
    // Hash grid of cell size 2r for the non-overlap test.
    const double cell = 2.0 * r;
    auto key = [&]( double x, double y, double z )
    {
        const auto ix = static_cast<std::int64_t>( std::floor( x / cell ) ) & 0x1fffff;
        const auto iy = static_cast<std::int64_t>( std::floor( y / cell ) ) & 0x1fffff;
        const auto iz = static_cast<std::int64_t>( std::floor( z / cell ) ) & 0x1fffff;
        return ( ix << 42 ) | ( iy << 21 ) | iz;
    };
    std::unordered_multimap<std::int64_t, Index> grid;
    const double reach = big_r - r;
    for ( Index i = 0; i < n; )
    {
        const double x = rng.uniform( -reach, reach ), y = rng.uniform( -reach, reach ),
                     z = rng.uniform( -reach, reach );
        if ( x * x + y * y + z * z > reach * reach )
            continue;
        bool free = true;
        for ( int dx = -1; dx <= 1 && free; ++dx )
            for ( int dy = -1; dy <= 1 && free; ++dy )
                for ( int dz = -1; dz <= 1 && free; ++dz )
                {
                    auto range = grid.equal_range( key( x + dx * cell, y + dy * cell, z + dz * cell ) );
                    for ( auto it = range.first; it != range.second && free; ++it )
                    {
                        const Index j = it->second;
                        const double ex = p.x( j, 0 ) - x, ey = p.x( j, 1 ) - y, ez = p.x( j, 2 ) - z;
                        free = ex * ex + ey * ey + ez * ez >= 4.0 * r * r;
                    }
                }
        if ( !free )
            continue;
        p.x( i, 0 ) = x;
        p.x( i, 1 ) = y;
        p.x( i, 2 ) = z;
        p.v( i, 0 ) = -omega_z * y;
        p.v( i, 1 ) = omega_z * x;
        p.v( i, 2 ) = 0.0;
        for ( int d = 0; d < 3; ++d )
        {
            p.omega( i, d ) = d == 2 ? omega_z : 0.0;
            p.force( i, d ) = 0.0;
            p.torque( i, d ) = 0.0;
        }
        p.radius( i ) = r;
        p.mass( i ) = m;
        p.inertia( i ) = 0.4 * m * r * r;
        p.id( i ) = i;
        p.group( i ) = 0;
        grid.emplace( key( x, y, z ), i );
        ++i;
    }
    return p;
}

HostState makeInitialState( const Config& config, Random& rng )
{
    if ( config.getString( "initial.kind" ) == "file" )
    {
        const std::string& path = config.getString( "initial.file" );
        if ( path.empty() )
            throw InputError( config.sourceName() + ": initial.kind = \"file\" needs initial.file (an HDF5 snapshot)" );
        return readSnapshot( path ).particles;
    }
    return makeCloud( config, rng );
}
} // namespace rubble
