#pragma once
// Rigid walls with the same contact law as particles and their own history: an infinite plane, the
// inside of a spherical shell, and the shell oscillating sinusoidally along z (the shaking step).
#include "core/Types.hpp"
#include "core/Units.hpp"

namespace rubble
{
struct Wall
{
    enum Kind : int
    {
        Plane = 0, // particles on the side `normal` points to
        Shell = 1  // particles inside a sphere of `radius` about `point`
    };
    int kind = Plane;
    Vec3 point;             // plane: a point on it; shell: centre at rest
    Vec3 normal{ 0, 0, 1 }; // plane: unit normal into the particles' side
    double radius = 0;      // shell radius, m
    double amplitude = 0;   // oscillation along z: amplitude (m) ...
    double frequency = 0;   // ... and frequency (Hz); 0 = static

    static Wall plane( const Vec3& point, const Vec3& normal )
    {
        Wall w;
        w.kind = Plane;
        w.point = point;
        w.normal = ( 1.0 / norm( normal ) ) * normal;
        return w;
    }
    static Wall shell( const Vec3& centre, double radius, double amplitude = 0, double frequency = 0 )
    {
        Wall w;
        w.kind = Shell;
        w.point = centre;
        w.radius = radius;
        w.amplitude = amplitude;
        w.frequency = frequency;
        return w;
    }

    // Displacement and velocity of the wall at time t: A sin(2 pi f t) z.
    KOKKOS_INLINE_FUNCTION Vec3 offset( double t ) const
    {
        return Vec3( 0, 0, amplitude * Kokkos::Experimental::sin( 2.0 * units::pi * frequency * t ) );
    }
    KOKKOS_INLINE_FUNCTION Vec3 velocity( double t ) const
    {
        const double w = 2.0 * units::pi * frequency;
        return Vec3( 0, 0, amplitude * w * Kokkos::Experimental::cos( w * t ) );
    }

    // For a sphere at x: the unit normal towards the wall and the distance from the centre to the
    // wall (the gap; overlap = r - gap).
    KOKKOS_INLINE_FUNCTION void geometry( const Vec3& x, double t, Vec3& n, double& gap ) const
    {
        const Vec3 p = point + offset( t );
        if ( kind == Plane )
        {
            gap = dot( x - p, normal );
            n = -normal;
        }
        else
        {
            const Vec3 d = x - p;
            const double rho = norm( d );
            gap = radius - rho;
            n = rho > 0 ? ( 1.0 / rho ) * d : Vec3( 0, 0, 1 );
        }
    }
};
} // namespace rubble
