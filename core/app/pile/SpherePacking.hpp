#pragma once
// A packing of spheres (centres, radii, group tags) as the builder passes it between its steps,
// and the measurements made on it.
#include "core/Snapshot.hpp"

#include <vector>

namespace rubble
{
struct SpherePacking
{
    std::vector<Vec3> centre;   // m
    std::vector<double> radius; // m
    std::vector<int> group;     // 0 = shell/uniform, 1 = core

    std::size_t size() const { return centre.size(); }
    void add( const Vec3& x, double r, int g = 0 )
    {
        centre.push_back( x );
        radius.push_back( r );
        group.push_back( g );
    }
    double solidVolume() const; // sum 4/3 pi r^3
};

// Particles of a snapshot (positions and radii; velocities dropped).
SpherePacking packingFromState( const HostState& s );

// A state at rest with masses from grain densities rho[group], ids 0..N-1 in packing order.
HostState stateFromPacking( const SpherePacking& p, const std::vector<double>& grain_density );

// Reorders the spheres along the Morton curve of their centres (21 bits per axis of the bounding
// cube; ties by the coordinates), so that neighbours in space are neighbours in the arrays. The
// result depends on the positions only, not on the order given. A random packing comes out of the
// procedure in the random order of its cloud, which costs the contact kernels up to ~1.4x on
// 100,000 spheres (docs/performance.md, "Particle order"); the builder writes its random piles so.
void sortIntoMortonOrder( SpherePacking& p );

// Moves the centroid of the sphere volumes to the origin.
void recentre( SpherePacking& p );

// Fraction of the ball |x - c| < R filled by the spheres, with the exact sphere-sphere lens volume
// of spheres cut by the ball's surface (no centre-counting bias).
double packingFractionInBall( const SpherePacking& p, const Vec3& c, double R );

// Radius about the origin inside which the spheres fill `fraction` of the total solid volume.
double radiusHolding( const SpherePacking& p, double fraction );
} // namespace rubble
