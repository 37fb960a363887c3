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
// The same law for one pair in scalar form, branch-free so that it vectorises (the tree walk's lists): with D = max(d,
// s), a = G m d_vec / D^3 and phi = -G m (3 D^2 - d^2) / (2 D^3) give both branches above (d >= s: G m d_vec / d^3 and
// -G m / d). gm = G m_j; `self` masks a particle out of its own sum (d = 0). Needs s > 0 (radii are positive).
KOKKOS_INLINE_FUNCTION void softenedPairTerm( double dx, double dy, double dz, double s, double gm, bool self,
                                              double& ax, double& ay, double& az, double& ph )
{
    // `self` selects only the mass: its d = 0 gives D = s > 0, a finite term times g = 0. (A select of D2 as well kept
    // GCC from if-converting the tree walk's particle loops: they ran scalar, ~2x slower.)
    const double d2 = dx * dx + dy * dy + dz * dz;
    const double s2 = s * s;
    const double D2 = d2 > s2 ? d2 : s2;
    const double g = self ? 0.0 : gm;
    const double inv_D = 1.0 / Kokkos::Experimental::sqrt( D2 );
    const double gm_D3 = g * inv_D * inv_D * inv_D;
    ax += gm_D3 * dx;
    ay += gm_D3 * dy;
    az += gm_D3 * dz;
    ph -= 0.5 * gm_D3 * ( 3.0 * D2 - d2 );
}

struct GravityLaw
{
    double G = units::G;

    // Adds the pull of j (mass mj at displacement dx = x_j - x_i) to acc and potential phi. (The
    // branchy form: in the scalar direct sum it is 15% faster than softenedPairTerm, measured.)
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
