#pragma once
// Material parameters of the spring-dashpot-slider contact law (SPEC "Contact"; paper Eqs. 2-12).
// All runtime values: no compile-time physics switches.
#include "core/Types.hpp"

namespace rubble
{
struct ContactMaterial
{
    double k_n = 0.0;              // normal spring constant k_N, N/m
    double kt_over_kn = 2.0 / 7.0; // k_S / k_N (equal normal and tangential oscillation frequencies)
    double eps_n = 0.55;           // normal coefficient of restitution
    double eps_t = 0.55;           // tangential coefficient of restitution
    double mu_s = 1.0;             // sliding friction coefficient
    double mu_t = 1.3;             // twisting friction coefficient (Eq. 12)
    double mu_r = 1.05;            // rolling friction coefficient (Eq. 12)
    double beta = 0.5;             // shape parameter (Eqs. 11-12)
    // contact.spring_frame: true = "pair" (springs turn with n and about n by the pair's mean spin,
    // SPEC); false = "normal" (springs only follow a change of n: not frame-indifferent).
    bool spring_frame_pair = true;

    KOKKOS_INLINE_FUNCTION double kS() const { return kt_over_kn * k_n; }
};

// Damping coefficient of a linear spring k between reduced mass mu that gives restitution eps:
// C = -2 ln(eps) sqrt(k mu / (pi^2 + ln^2 eps))  (SPEC; eps = 1 gives C = 0).
KOKKOS_INLINE_FUNCTION double dampingCoefficient( double k, double mu, double eps )
{
    const double le = Kokkos::Experimental::log( eps );
    return -2.0 * le * Kokkos::Experimental::sqrt( k * mu / ( 9.869604401089358 + le * le ) );
}

// Duration of a linear spring-dashpot collision: pi / omega_d, omega_d^2 = (k/mu) pi^2/(pi^2 + ln^2 eps).
KOKKOS_INLINE_FUNCTION double contactDuration( double k, double mu, double eps )
{
    const double le = Kokkos::Experimental::log( eps );
    return Kokkos::Experimental::sqrt( mu / k * ( 9.869604401089358 + le * le ) );
}
} // namespace rubble
