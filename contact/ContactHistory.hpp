#pragma once
// The persistent state of one contact (SPEC "History"): the tangential spring delta_S (m), the
// rolling angular displacement delta_R (rad), the contact normal of the previous evaluation (for
// the springs' turn with the pair), and the twisting angle: delta_T is always along the normal
// (SPEC: "twist kept along n"), so it is stored as the scalar delta_t with delta_T = delta_t n
// (80 bytes per contact instead of 96). It belongs to the pair of stable ids.
#include "core/Types.hpp"

namespace rubble
{
struct ContactHistory
{
    Vec3 delta_s, delta_r, normal_prev;
    double delta_t = 0.0; // rad, along normal_prev
};

// A contact's identity: (id of the owner i, id of the partner j) for particle pairs, and
// (particle id, kWallKeyTag + wall index) for particle-wall contacts.
struct ContactKey
{
    ParticleId a = 0, b = 0;
    KOKKOS_INLINE_FUNCTION bool operator==( const ContactKey& o ) const { return a == o.a && b == o.b; }
};
inline constexpr ParticleId kWallKeyTag = ParticleId( 1 ) << 63;
} // namespace rubble
