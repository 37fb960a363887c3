#pragma once
// What every contact model sees and returns (independent of the law): the geometry and kinematics
// of one contact from particle i's side (pairContact, wallContact; SPEC "Contact" definitions), and
// the force and torques on i and j (ContactResult).
#include "core/Types.hpp"

namespace rubble
{
// Geometry and kinematics of one contact, seen from particle i.
struct ContactPoint
{
    Vec3 n;                // unit normal from i towards j (towards the wall)
    double overlap = 0;    // x = r_i + r_j - |x_j - x_i| > 0
    double l_i = 0;        // lever arm r_i - x/2 (contact point at the middle of the overlap)
    double l_j = 0;        // lever arm r_j - x/2 (unused for walls)
    double roll_lever = 0; // 1/2 (1/l_i - 1/l_j) of Eq. 7 (1/l_j = 0 for a wall: infinite radius)
    double R = 0;          // effective radius r_i r_j / (r_i + r_j); r_i for a wall
    double mu = 0;         // reduced mass m_i m_j / (m_i + m_j); m_i for a wall
    Vec3 v_c;              // velocity of j's contact point relative to i's
    Vec3 dw;               // omega_j - omega_i
    double spin_n = 0;     // the pair's mean spin about n, 1/2 (omega_i + omega_j).n; omega_i.n for a wall
};

struct ContactResult
{
    Vec3 force_i;  // F_N + F_S on i (j gets -force_i)
    Vec3 torque_i; // l_i n x F_S + M_T + M_R
    Vec3 torque_j; // l_j n x F_S - M_T - M_R
};

// What a pair's evaluation leaves for its partner j (i sums its own share as it evaluates: PairList).
struct PartnerShare
{
    Vec3 force_i; // j gets -force_i
    Vec3 torque_j;
};

// A particle's force and torque from the pairs it owns, summed in slot order (the gather goes on
// from here with the pairs where it is the partner, then its walls).
struct OwnedShare
{
    Vec3 force;
    Vec3 torque;
};

// Pair of spheres: SPEC "Contact" definitions.
KOKKOS_INLINE_FUNCTION ContactPoint pairContact( const Vec3& xi, const Vec3& xj, double ri, double rj, double mi,
                                                 double mj, const Vec3& vi, const Vec3& vj, const Vec3& wi,
                                                 const Vec3& wj )
{
    ContactPoint c;
    const Vec3 d = xj - xi;
    const double dist = norm( d );
    c.n = ( 1.0 / dist ) * d;
    c.overlap = ri + rj - dist;
    c.l_i = ri - 0.5 * c.overlap;
    c.l_j = rj - 0.5 * c.overlap;
    c.roll_lever = 0.5 * ( c.l_j - c.l_i ) / ( c.l_i * c.l_j ); // (one division)
    c.R = ri * rj / ( ri + rj );
    c.mu = mi * mj / ( mi + mj );
    c.v_c = ( vj - c.l_j * cross( wj, c.n ) ) - ( vi + c.l_i * cross( wi, c.n ) );
    c.dw = wj - wi;
    c.spin_n = 0.5 * dot( wi + wj, c.n );
    return c;
}

// Sphere against a wall whose contact point moves with velocity v_wall (walls do not rotate).
// n points from the sphere's centre towards the wall; gap = distance from the centre to the wall.
KOKKOS_INLINE_FUNCTION ContactPoint wallContact( const Vec3& n, double gap, double ri, double mi, const Vec3& vi,
                                                 const Vec3& wi, const Vec3& v_wall )
{
    ContactPoint c;
    c.n = n;
    c.overlap = ri - gap;
    c.l_i = ri - 0.5 * c.overlap;
    c.l_j = 0.0;
    c.roll_lever = 0.5 / c.l_i;
    c.R = ri;
    c.mu = mi;
    c.v_c = v_wall - ( vi + c.l_i * cross( wi, c.n ) );
    c.dw = -wi;
    c.spin_n = dot( wi, c.n );
    return c;
}

} // namespace rubble
