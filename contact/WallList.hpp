#pragma once
// The particle-wall contact list: for each owned particle, a slot per wall within r_i + skin
// (CSR by particle, walls in index order), keyed (particle id, kWallKeyTag + wall index).
#include "ContactSlots.hpp"
#include "Walls.hpp"

#include "core/ParticleState.hpp"

namespace rubble
{
template <class ExecSpace>
struct WallList
{
    using MemSpace = typename ExecSpace::memory_space;
    using IndexView = Kokkos::View<Index*, MemSpace>;

    IndexView offset;                  // particle i's slots: offset(i) .. offset(i + 1) - 1
    Kokkos::View<int*, MemSpace> wall; // the wall of each slot
    ContactSlots<MemSpace> slots;
    Kokkos::View<ContactKey*, MemSpace> key;    // per slot: (particle id, kWallKeyTag + wall index)
    Kokkos::View<ContactResult*, MemSpace> out; // per slot: the last evaluation's force and torque

    WallList();
    WallKeys<MemSpace> keys() const { return WallKeys<MemSpace>{ key }; }
    void build( const ExecSpace& space, const ParticleState<MemSpace>& p, const Kokkos::View<Wall*, MemSpace>& walls,
                double skin, double t );
};
} // namespace rubble
