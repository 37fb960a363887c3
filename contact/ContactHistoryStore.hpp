#pragma once
// Contact history across neighbour-list rebuilds and checkpoints (SPEC "History"): history is
// keyed by stable ids and never dropped while a contact touches. Before a rebuild the touching
// slots' (key, history) are collected (or an imported checkpoint's); after it every new slot takes
// the history of its key, or starts from zero. The checkpoint tables list the touching contacts in
// a canonical order (pairs by (id_i, id_j), walls by (wall, id)), independent of when the lists
// were built, so that restart = no restart bitwise.
#include "ContactSlots.hpp"

#include "core/Snapshot.hpp"

#include <vector>

namespace rubble
{
template <class ExecSpace>
struct ContactHistoryStore
{
    using MemSpace = typename ExecSpace::memory_space;

    Kokkos::View<ContactKey*, MemSpace> key; // the history to carry into the next build
    Kokkos::View<ContactHistory*, MemSpace> hist;
    bool import_pending = false; // key/hist hold an imported checkpoint: keep them at the next build

    // Before a rebuild: the touching pair and wall slots (unless an import is pending).
    void collect( const ExecSpace& space, const ContactSlots<MemSpace>& pairs, const ContactSlots<MemSpace>& walls );
    // After a rebuild: each slot's history from the carried set by key, or zero.
    void apply( const ExecSpace& space, ContactSlots<MemSpace>& pairs, ContactSlots<MemSpace>& walls ) const;
    // After apply: the carried set is in the slots; free it (it is collected anew at the next build).
    void release()
    {
        key = Kokkos::View<ContactKey*, MemSpace>();
        hist = Kokkos::View<ContactHistory*, MemSpace>();
    }
    // A checkpoint's tables seed the next build.
    void seed( const PairHistoryTable& pairs, const WallHistoryTable& walls );

    // The slots' keys readable on the host (the same memory, no copy, when the list lives there).
    using HostKeys = typename Kokkos::View<ContactKey*, MemSpace>::HostMirror;
    // The touching slots of a list in canonical order (its keys on the host in `key_out`).
    static std::vector<Index> touchingOrder( const ContactSlots<MemSpace>& slots, bool wall_order, HostKeys& key_out );
    // Checkpoint tables of the touching contacts, in canonical order.
    static PairHistoryTable pairTable( const ContactSlots<MemSpace>& pairs );
    static WallHistoryTable wallTable( const ContactSlots<MemSpace>& walls );
};
} // namespace rubble
