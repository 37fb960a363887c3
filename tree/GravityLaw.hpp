#pragma once
// Pairwise Newtonian gravity between spheres (SPEC "Gravity"): point masses, except that a pair
// whose centres are closer than the smaller radius s = min(r_i, r_j) (a deep overlap, which the
// contact law should prevent) feels the field inside a uniform sphere of radius s:
//   d >= s:  a_i = G m_j d_vec / d^3,          phi = -G m_j / d
//   d <  s:  a_i = G m_j d_vec / s^3,          phi = -G m_j (3 s^2 - d^2) / (2 s^3)
// Both are continuous at d = s; separated spheres (d >= r_i + r_j > s) are never softened.
#include "core/Types.hpp"
#include "core/Units.hpp"

namespace rubble
{
struct GravityLaw
{
    double G = units::G;

    // Adds the pull of j (mass mj at displacement dx = x_j - x_i) to acc and potential phi.
    KOKKOS_INLINE_FUNCTION void accumulate( const Vec3& dx, double mj, double s, Vec3& acc, double& phi ) const
    {
        const double d2 = norm2( dx );
        const double s2 = s * s;
        if ( d2 >= s2 )
        {
            const double inv_d = 1.0 / Kokkos::Experimental::sqrt( d2 );
            const double gm_d = G * mj * inv_d;
            acc += ( gm_d * inv_d * inv_d ) * dx;
            phi -= gm_d;
        }
        else
        {
            const double gm_s3 = G * mj / ( s2 * s );
            acc += gm_s3 * dx;
            phi -= 0.5 * gm_s3 * ( 3.0 * s2 - d2 );
        }
    }
};
} // namespace rubble
