#pragma once
// The neighbour list of particle pairs (SPEC "Contact"): candidate pairs within r_i + r_j + skin,
// each owned by the larger sphere (ties: the smaller id), which searches a cube of half-width
// 2 r_i + skin in the coarsest level of the cell list whose cells are no larger (CellList.hpp: a
// boulder visits ~5^3 cells of its size). Stored as a per-owner CSR of slots (count -> scan -> fill), each owner's
// partners sorted by id, and a reverse CSR (partner -> its slots, sorted by owner id) so that the
// force gather sums every particle's contacts in a fixed order without atomics. Slot and particle
// indices in the lists are 32-bit (4 bytes less per slot and array; a rank holds < 2^32 of each).
// An evaluation (ContactForces.hpp) runs per owner: it sums the owner's share as it goes and keeps
// per slot only the partner's (48 bytes, not the 72 of force and both torques).
#include "CellList.hpp"
#include "ContactSlots.hpp"

namespace rubble
{
template <class ExecSpace>
struct PairList
{
    using MemSpace = typename ExecSpace::memory_space;
    using IndexView = Kokkos::View<Index*, MemSpace>;
    using SlotIndex = std::uint32_t;
    using SlotIndexView = Kokkos::View<SlotIndex*, MemSpace>;

    IndexView own_offset; // owner i's slots: own_offset(i) .. own_offset(i + 1) - 1
    SlotIndexView slot_j; // the slot's partner (its owner: keys().owner(s), from own_offset)
    IndexView rev_offset; // partner j's slots: rev_slots(rev_offset(j) .. rev_offset(j + 1) - 1)
    SlotIndexView rev_slots;
    ContactSlots<MemSpace> slots;                  // history, touching
    Kokkos::View<ParticleId*, MemSpace> built_id;  // the particles' ids at the build (the slots' keys)
    Kokkos::View<PartnerShare*, MemSpace> partner; // per slot: the last evaluation's share of j
    Kokkos::View<OwnedShare*, MemSpace> owned;     // per owner: the sum over its slots
    // contact.force_sum = "scatter": per host thread q and particle k, what k received as partner at
    // this evaluation from the owners q evaluated (force, torque, contacts, one pad: 64 bytes);
    // the gather adds and zeroes it (ContactForces.hpp "Force sums").
    Kokkos::View<double** [8], MemSpace> received;
    // The particles thread q wrote into at this evaluation: received_first(q) .. received_last(q)
    // (first > last: none), so that the gather reads only those rows.
    IndexView received_first, received_last;
    Index n_owners = 0; // owners 0 .. n_owners - 1 (the owned particles)

    PairList();
    // Slot s's key (id_i, id_j).
    PairKeys<MemSpace> keys() const { return PairKeys<MemSpace>{ own_offset, n_owners, slot_j, built_id }; }
    // Rebuilds the slots of p's owned particles from the cell list (history not set). With a
    // non-empty `mine` (several MPI ranks, docs/parallel.md) only the pairs with a particle of this
    // rank get a slot: each rank stores its share of the list, not all of it.
    void build( const ExecSpace& space, const ParticleState<MemSpace>& p, const CellList<ExecSpace>& cells,
                const Kokkos::View<std::uint8_t*, MemSpace>& mine = Kokkos::View<std::uint8_t*, MemSpace>() );
    // The evaluation's scratch (partner, owned: written by every evaluation, read by its gather and
    // the stress export) is freed during a rebuild, whose carried history is the memory peak
    // (docs/performance.md, "Memory"), and sized by the next evaluation.
    void releaseShares()
    {
        partner = Kokkos::View<PartnerShare*, MemSpace>();
        owned = Kokkos::View<OwnedShare*, MemSpace>();
    }
    // Whether this evaluation's partner shares are there (exportPairForces reads them).
    bool hasShares() const { return slots.size == 0 || partner.extent( 0 ) >= slots.size; }
    // A newly allocated partner array is zeroed: the gather may weigh every slot's share by its
    // touching flag, so a share must be finite (zeros, or an earlier evaluation's values), never
    // uninitialised memory.
    // shares: the per-slot partner shares (the gather's, or kept for exportPairForces);
    // scatter_threads > 0: the received buffers for that many host threads and n_all particles
    // (zeroed when allocated; each gather leaves them zeroed).
    void sizeShares( bool shares = true, int scatter_threads = 0, Index n_all = 0 );
};
} // namespace rubble
