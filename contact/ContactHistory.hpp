#pragma once
// The persistent state of one contact (SPEC "History"): the tangential spring delta_S (m), the
// twisting and rolling angular displacements delta_T, delta_R (rad), and the contact normal of the
// previous evaluation (for the twisting frame update). It belongs to the pair of stable ids.
#include "core/Types.hpp"

namespace rubble
{
struct ContactHistory
{
    Vec3 delta_s, delta_t, delta_r, normal_prev;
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
