#pragma once
// Stress in a granular assembly (paper Sec. 3.3.1, Bagi 1996), compression negative:
//   particle  sigma_i = (1/V_i) sum_k x^{ik} (x) f^{ik}                              (Eq. 15)
//   RVE       sigma_j = (1/V_RVE) sum_{i in j} V_i sigma_i, V_RVE = sum V_i          (Eq. 16)
// x^{ik}: branch vector from the centre of i to the contact point (the middle of the overlap,
// SPEC), f^{ik} the contact force on i. RVEs: a spatial tree splits the particles at the median
// of their longest extent until each holds at most sqrt(2) x rve_particles (so each RVE holds
// between 1/sqrt(2) and sqrt(2) times the target, ~300).
// Per RVE: principal stresses of the symmetric part s1 >= s2 >= s3 (s1 the least compressive),
// the size of the antisymmetric part |A| / |S| (Frobenius), and (Eqs. 20-21)
//   p_j = (s1 + s2 + s3)/3 (mean stress, compression negative; Eq. 21b), s_j = (s1 - s3)/2 (Eq. 21a),
//   theta_j = asin[(s3 - s1)/(s1 + s3)] (Eq. 20, Mohr's circle of s1, s3), the mobilized friction angle.
// theta_j is undefined (NaN) where that circle is not in compression (s1 + s3 >= 0).
// p_max is the most compressive p_j (the most negative).
#include "core/Types.hpp"

#include <array>
#include <cstdint>
#include <vector>

namespace rubble
{
using Tensor3 = std::array<double, 9>; // row-major

struct PairForce
{
    std::size_t i, j;
    Vec3 force_i; // contact force on i (j gets -force_i)
};

struct RveStress
{
    std::size_t particles = 0;
    Vec3 centre;                       // mean position of its particles, m
    double volume = 0;                 // m^3
    Tensor3 sigma{};                   // Pa
    std::array<double, 3> principal{}; // s1 >= s2 >= s3, Pa
    double antisymmetry = 0, p = 0, s = 0, theta_deg = 0;
};

struct StressField
{
    std::vector<Tensor3> particle; // Eq. 15 per particle (zeros without a cell)
    std::vector<int> rve;          // RVE of each particle (-1: not in any)
    std::vector<RveStress> rves;
    // Extremes over the RVEs (index -1 when there is none).
    double s_max = 0, p_max = 0, theta_max_deg = 0, antisymmetry_max = 0;
    int rve_s_max = -1, rve_p_max = -1, rve_theta_max = -1;
    Tensor3 total_moment{}; // sum_i V_i sigma_i over all particles (the virial of the contacts), N m
};

// Particles take part when volume[i] > 0 and (selected empty or selected[i]).
StressField granularStress( const std::vector<Vec3>& x, const std::vector<double>& radius,
                            const std::vector<double>& volume, const std::vector<PairForce>& contacts,
                            std::size_t rve_particles, const std::vector<std::uint8_t>& selected = {} );

// RVE partition alone (for tests): group index per selected particle, -1 otherwise.
std::vector<int> partitionRves( const std::vector<Vec3>& x, const std::vector<std::uint8_t>& take,
                                std::size_t rve_particles );
} // namespace rubble
