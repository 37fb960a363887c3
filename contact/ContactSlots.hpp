#pragma once
// The per-contact arrays of a contact list (pairs, walls): history and whether it touched at the
// last evaluation, and each list's slot -> key (what a contact's history belongs to across
// rebuilds and checkpoints). What an evaluation leaves for the gather is the list's own
// (PairList, WallList).
#include "ContactGeometry.hpp"
#include "ContactHistory.hpp"

#include "core/DeviceAlgorithms.hpp"

#include <Kokkos_Core.hpp>

#include <cstdint>

namespace rubble
{
// Capacity grows, never shrinks.
template <class MemSpace>
struct ContactSlots
{
    Kokkos::View<ContactHistory*, MemSpace> hist;
    Kokkos::View<std::uint8_t*, MemSpace> active;
    Index size = 0;

    void resize( Index m )
    {
        ensureSize( hist, m, "rubble::ContactSlots::hist" );
        ensureSize( active, m, "rubble::ContactSlots::active" );
        size = m;
    }
};

// The owner of pair slot s: the i with own(i) <= s < own(i + 1) (binary search of the owners' CSR;
// no stored slot -> owner index, 4 bytes less per slot).
template <class OffsetView>
KOKKOS_INLINE_FUNCTION Index ownerOfSlot( const OffsetView& own, Index n_owners, Index s )
{
    Index lo = 0, hi = n_owners; // own(lo) <= s < own(hi)
    while ( hi - lo > 1 )
    {
        const Index mid = lo + ( hi - lo ) / 2;
        if ( own( mid ) <= s )
            lo = mid;
        else
            hi = mid;
    }
    return lo;
}

// A pair slot's key (id_i, id_j), from its particles and the ids they had when the list was built
// (held with the list, so a reorder or a new state since the build does not change it): no stored
// key, 16 bytes less per slot.
template <class OffsetView, class SlotView, class IdView>
struct PairKeysOf
{
    OffsetView own;
    Index n_owners = 0;
    SlotView sj;
    IdView id;
    KOKKOS_INLINE_FUNCTION Index owner( Index s ) const { return ownerOfSlot( own, n_owners, s ); }
    KOKKOS_INLINE_FUNCTION ContactKey operator()( Index s ) const
    {
        return ContactKey{ id( owner( s ) ), id( sj( s ) ) };
    }
};

// A wall slot's key (particle id, kWallKeyTag + wall index), stored at the build.
template <class KeyView>
struct StoredKeysOf
{
    KeyView key;
    KOKKOS_INLINE_FUNCTION ContactKey operator()( Index s ) const { return key( s ); }
};

template <class MemSpace>
using PairKeys = PairKeysOf<Kokkos::View<Index*, MemSpace>, Kokkos::View<std::uint32_t*, MemSpace>,
                            Kokkos::View<ParticleId*, MemSpace>>;
template <class MemSpace>
using WallKeys = StoredKeysOf<Kokkos::View<ContactKey*, MemSpace>>;
// The same keys readable on the host (no copy where the list lives there).
template <class MemSpace>
using HostPairKeys = PairKeysOf<typename Kokkos::View<Index*, MemSpace>::HostMirror,
                                typename Kokkos::View<std::uint32_t*, MemSpace>::HostMirror,
                                typename Kokkos::View<ParticleId*, MemSpace>::HostMirror>;
template <class MemSpace>
using HostWallKeys = StoredKeysOf<typename Kokkos::View<ContactKey*, MemSpace>::HostMirror>;

template <class MemSpace>
HostPairKeys<MemSpace> onHost( const PairKeys<MemSpace>& k )
{
    HostPairKeys<MemSpace> h;
    h.own = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), k.own );
    h.n_owners = k.n_owners;
    h.sj = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), k.sj );
    h.id = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), k.id );
    return h;
}

template <class MemSpace>
HostWallKeys<MemSpace> onHost( const WallKeys<MemSpace>& k )
{
    HostWallKeys<MemSpace> h;
    h.key = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), k.key );
    return h;
}
} // namespace rubble
