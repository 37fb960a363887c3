#pragma once
// Contact history across neighbour-list rebuilds and checkpoints (SPEC "History"): history is
// keyed by stable ids and never dropped while a contact touches. Before a rebuild the touching
// slots' (key, history) are collected (or an imported checkpoint's); after it every new slot takes
// the history of its key, or starts from zero. The checkpoint tables list the touching contacts in
// a canonical order (pairs by (id_i, id_j), walls by (wall, id)), independent of when the lists
// were built, so that restart = no restart bitwise.
#include "ContactSlots.hpp"

#include "core/Snapshot.hpp"

#include <algorithm>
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
    void collect( const ExecSpace& space, const ContactSlots<MemSpace>& pairs, const PairKeys<MemSpace>& pair_keys,
                  const ContactSlots<MemSpace>& walls, const WallKeys<MemSpace>& wall_keys );
    // After a rebuild: each slot's history from the carried set by key, or zero.
    void apply( const ExecSpace& space, ContactSlots<MemSpace>& pairs, const PairKeys<MemSpace>& pair_keys,
                ContactSlots<MemSpace>& walls, const WallKeys<MemSpace>& wall_keys ) const;
    // After apply: the carried set is in the slots; free it (it is collected anew at the next build).
    void release()
    {
        key = Kokkos::View<ContactKey*, MemSpace>();
        hist = Kokkos::View<ContactHistory*, MemSpace>();
    }
    // A checkpoint's tables seed the next build.
    void seed( const PairHistoryTable& pairs, const WallHistoryTable& walls );

    // The touching slots of a list in canonical order (pairs by (id_i, id_j), walls by (wall, id)),
    // given its keys on the host.
    template <class HostKeys>
    static std::vector<Index> touchingOrder( const ContactSlots<MemSpace>& slots, const HostKeys& keys,
                                             bool wall_order );
    // Checkpoint tables of the touching contacts, in canonical order.
    static PairHistoryTable pairTable( const ContactSlots<MemSpace>& pairs, const PairKeys<MemSpace>& keys );
    static WallHistoryTable wallTable( const ContactSlots<MemSpace>& walls, const WallKeys<MemSpace>& keys );
    // The pair table's rows a block at a time (the canonical order is found once; valid until the
    // list changes: write it before the next step).
    static PairHistoryBlocks pairBlocks( const ContactSlots<MemSpace>& pairs, const PairKeys<MemSpace>& keys );
};

template <class ExecSpace>
template <class HostKeys>
inline std::vector<Index> ContactHistoryStore<ExecSpace>::touchingOrder( const ContactSlots<MemSpace>& slots,
                                                                         const HostKeys& keys, bool wall_order )
{
    const Index m = slots.size;
    std::vector<Index> order;
    if ( m == 0 )
        return order;
    // (A mirror: on a host backend the list itself, so that a checkpoint of a large run does not
    // copy every slot: docs/performance.md, "Memory".)
    const auto active = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), slots.active );
    for ( Index s = 0; s < m; ++s )
        if ( active( s ) )
            order.push_back( s );
    const auto before = [&]( Index x, Index y )
    {
        const ContactKey a = keys( x ), b = keys( y );
        if ( wall_order )
            return a.b != b.b ? a.b < b.b : a.a < b.a;
        return a.a != b.a ? a.a < b.a : a.b < b.b;
    };
    // (Pair slots are usually in this order already: owners by index, partners by id.)
    if ( !std::is_sorted( order.begin(), order.end(), before ) )
        std::sort( order.begin(), order.end(), before );
    return order;
}

} // namespace rubble
