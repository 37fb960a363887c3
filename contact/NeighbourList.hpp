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
// contact.force_sum = "scatter": the owners' fixed groups (a group's owners are evaluated by one
// thread, in order; the groups go to the threads as they come free). 8: four per thread at two
// threads, and 1.6 rows per particle on the peer beds, 1.3 on a Morton-ordered pile (16 groups:
// more rows, slower; docs/performance.md). At most this many threads share the evaluation.
inline constexpr int kScatterGroups = 8;

// The scatter's owner groups: group g holds owners start[g] .. start[g + 1] - 1. Chosen once, at
// the run's first scatter evaluation, from that list (balanced(): even cost by slot count, so that
// the threads' halves finish together: a pair is owned by one of its spheres, so a group owns the
// pairs across its boundary with the groups after it and the last owns none), then kept for the
// run, also across list builds and in its checkpoints (ContactSolver::scatterGroups): the sums do not
// depend on the thread count or on when the list was built.
struct ScatterGroups
{
    Index start[kScatterGroups + 1] = {};

    // Whether these are groups of n_owners owners (a default-constructed set is of none).
    bool cover( Index n_owners ) const { return start[kScatterGroups] == n_owners && n_owners > 0; }
    // The group of owner k: the last g with start[g] <= k (a group may be empty).
    KOKKOS_INLINE_FUNCTION int of( Index k ) const
    {
        int g = 0;
        while ( g + 1 < kScatterGroups && start[g + 1] <= k )
            ++g;
        return g;
    }
    // Groups of even cost, an owner costing 1 and each of its slots 2 (from the owners' slot offsets
    // own_offset(0 .. n_owners), host memory).
    template <class OffsetView>
    static ScatterGroups balanced( const OffsetView& own_offset, Index n_owners )
    {
        ScatterGroups out;
        const double slot_cost = 2.0;
        const double total = double( n_owners ) + slot_cost * double( own_offset( n_owners ) );
        Index i = 0;
        for ( int g = 1; g < kScatterGroups; ++g )
        {
            const double target = total * g / kScatterGroups;
            while ( i < n_owners && double( i ) + slot_cost * double( own_offset( i ) ) < target )
                ++i;
            out.start[g] = i;
        }
        out.start[kScatterGroups] = n_owners;
        return out;
    }
};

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
    Kokkos::View<OwnedShare*, MemSpace> owned;     // per owner: the sum over its slots (gather)
    // contact.force_sum = "scatter" (ContactForces.hpp "Force sums"): the owners fall into
    // kScatterGroups fixed groups (`groups`); group g adds its owners' sums and its partner
    // terms to its own rows of `received` (force, torque, touching contacts, one pad: 64 bytes):
    // rows group_row(g) .. for its owners in order, then one for each particle outside the group
    // that is partner of one of its owners (slot_row(s): the row of slot s's partner). The gather
    // adds, per particle k, its rows in group order: its owner row, and the rows other groups gave
    // it (extra_row(extra_offset(k) ..), ascending), and zeroes them. Set by the first scatter
    // evaluation after a build (sizeShares; host code: the scatter runs on host backends only).
    Kokkos::View<double* [8], MemSpace> received;
    Kokkos::View<std::uint32_t*, MemSpace> slot_row, extra_row;
    IndexView group_row, extra_offset; // (group_row empty: no rows built since the last build)
    ScatterGroups groups;              // (kept across builds; chosen by the first rows built)
    Index n_owners = 0;                // owners 0 .. n_owners - 1 (the owned particles)

    PairList();
    // Slot s's key (id_i, id_j).
    PairKeys<MemSpace> keys() const { return PairKeys<MemSpace>{ own_offset, n_owners, slot_j, built_id }; }
    // Rebuilds the slots of p's owned particles from the cell list (history not set). With a
    // non-empty `mine` (several MPI ranks, docs/parallel.md) only the pairs with a particle of this
    // rank get a slot: each rank stores its share of the list, not all of it.
    void build( const ExecSpace& space, const ParticleState<MemSpace>& p, const CellList<ExecSpace>& cells,
                const Kokkos::View<std::uint8_t*, MemSpace>& mine = Kokkos::View<std::uint8_t*, MemSpace>() );
    // The evaluation's scratch (partner, owned, the scatter's rows: written by every evaluation, read by
    // its gather and the stress export) is freed during a rebuild, whose carried history is the memory peak
    // (docs/performance.md, "Memory"), and sized by the next evaluation.
    void releaseShares()
    {
        partner = Kokkos::View<PartnerShare*, MemSpace>();
        owned = Kokkos::View<OwnedShare*, MemSpace>();
        releaseRows();
    }
    void releaseRows()
    {
        received = Kokkos::View<double* [8], MemSpace>();
        slot_row = extra_row = Kokkos::View<std::uint32_t*, MemSpace>();
        group_row = extra_offset = IndexView();
    }
    // Whether this evaluation's partner shares are there (exportPairForces reads them).
    bool hasShares() const { return slots.size == 0 || partner.extent( 0 ) >= slots.size; }
    // A newly allocated partner array is zeroed: the gather may weigh every slot's share by its
    // touching flag, so a share must be finite (zeros, or an earlier evaluation's values), never
    // uninitialised memory.
    // shares: the per-slot partner shares (the gather's, or kept for exportPairForces);
    // scatter: the groups' rows (zeroed when allocated; each gather leaves them zeroed).
    void sizeShares( bool shares = true, bool scatter = false );

  private:
    // The scatter's rows of the slots now (host memory: the scatter runs on host backends only).
    void buildScatterRows();
};
} // namespace rubble
