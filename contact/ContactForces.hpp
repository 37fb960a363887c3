#pragma once
// The generic force kernels, templated on the contact model (SpringDashpotSlider is the first; a
// model is a copyable type with KOKKOS_INLINE_FUNCTION ContactResult evaluate(const ContactPoint&,
// double dt, ContactHistory&) const). One kernel per list evaluates each slot's geometry and the
// model; the gather then sums, per particle and in a fixed order, the slots it owns, those it is
// partner of and its wall slots. No atomics: with either force sum (below) the result does not
// depend on the thread count (bitwise).
//
// Force sums (contact.force_sum). "gather" (the default): the pair kernel leaves each partner's
// share per slot and the gather adds them per particle in owner id order. "scatter" (host only,
// one rank): the owners fall into kScatterGroups groups of even cost, chosen from the run's first
// list and then kept (NeighbourList.hpp ScatterGroups; in checkpoints), each evaluated
// in order by one thread (the groups go to the threads as they come free), and each group adds its
// owners' sums and partner terms at once to its own rows (PairList::received: one per owner and
// per outside partner); the gather adds, per particle, its rows in group order. No per-slot share
// is written or read back (1.25-1.35x on a 100,000-sphere bed, one thread, docs/performance.md).
// Either way the bits do not depend on the thread count, nor on when the list was built; the two
// sums differ in round-off.
//
// Rank share (a run on several MPI ranks, docs/parallel.md): with a non-empty mask a rank
// evaluates only the slots that touch a particle it owns (a pair across two ranks' particles is
// evaluated on both, with the same inputs and so the same bits), counts a pair where it owns the
// pair's first particle, and gathers only its own particles. Empty mask: every particle.
#include "ContactGeometry.hpp"
#include "ContactLanes.hpp"
#include "NeighbourList.hpp"
#include "SlotPrefetch.hpp"
#include "WallList.hpp"

#include <type_traits>

namespace rubble
{
struct ContactCounts
{
    double max_overlap = 0.0; // m
    Index touching = 0;
};

// A slot whose spheres do not touch: the contact ends, its springs are gone.
template <class Active>
KOKKOS_FORCEINLINE_FUNCTION void endContact( ContactHistory& hist, const Active& active, Index s )
{
    hist = ContactHistory();
    active( s ) = 0;
}

// One slot: the model where the contact touches (its force to `take`, touching, the overlap
// counted), else its springs are gone (the contact ended).
template <class Model, class Active, class Take>
KOKKOS_FORCEINLINE_FUNCTION void evaluateSlot( const Model& model, const ContactPoint& cp, double dt,
                                               ContactHistory& hist, const Active& active, Index s, double& max_overlap,
                                               Index& touching, bool counted, Take&& take )
{
    if ( cp.overlap > 0.0 )
    {
        take( model.evaluate( cp, dt, hist ) );
        active( s ) = 1;
        if ( counted )
            ++touching;
        if ( cp.overlap > max_overlap )
            max_overlap = cp.overlap;
    }
    else
        endContact( hist, active, s );
}

// How an evaluation leaves the partner terms (Force sums, above): per-slot shares for the gather
// (or for exportPairForces), and/or added to the owner's group's rows.
struct PartnerTerms
{
    bool shares = true;
    bool scatter = false;
};

// Adds a force, a torque and a contact count to a scatter row (PairList::received).
template <class Received>
KOKKOS_FORCEINLINE_FUNCTION void addToRow( const Received& received, Index row, const Vec3& force, const Vec3& torque,
                                           double contacts )
{
    double* r = &received( row, 0 );
    r[0] += force.x;
    r[1] += force.y;
    r[2] += force.z;
    r[3] += torque.x;
    r[4] += torque.y;
    r[5] += torque.z;
    r[6] += contacts;
}

template <class MemSpace>
using OwnedMask = Kokkos::View<std::uint8_t*, MemSpace>;

// Whether particle i is this rank's (every particle when the mask is empty).
template <class Mask>
KOKKOS_INLINE_FUNCTION bool isMine( const Mask& mine, Index i )
{
    return mine.extent( 0 ) == 0 || mine( i ) != 0;
}

// This rank's share of the work on several ranks: its particles (the mask, and listed, so that no
// rank walks the others'). Its pair list holds only the pairs with one of them (PairList::build).
// An empty mask: one rank, everything.
template <class MemSpace>
struct RankShare
{
    using ParticleView = Kokkos::View<Index*, MemSpace>;
    OwnedMask<MemSpace> mine;
    ParticleView particles; // ascending
    bool all() const { return mine.extent( 0 ) == 0; }
};

// What the pair-slot kernels read and write: the particles' state and the list's arrays (Views,
// copied into the kernels).
template <class ExecSpace, class MemSpace = typename ExecSpace::memory_space>
struct PairSlotViews
{
    typename ParticleState<MemSpace>::Vec3View x;
    typename ParticleState<MemSpace>::ScalarView r, mass;
    typename PairList<ExecSpace>::IndexView own;
    typename PairList<ExecSpace>::SlotIndexView sj;
    decltype( ContactSlots<MemSpace>::hist ) hist;
    decltype( ContactSlots<MemSpace>::active ) active;
    decltype( PairList<ExecSpace>::partner ) partner;
    decltype( PairList<ExecSpace>::owned ) owned;
    decltype( PairList<ExecSpace>::received ) received;
    decltype( PairList<ExecSpace>::slot_row ) slot_row;
    decltype( PairList<ExecSpace>::group_row ) group_row;
    ScatterGroups groups;

    PairSlotViews( const ParticleState<MemSpace>& p, const PairList<ExecSpace>& list )
        : x( p.x ), r( p.radius ), mass( p.mass ), own( list.own_offset ), sj( list.slot_j ), hist( list.slots.hist ),
          active( list.slots.active ), partner( list.partner ), owned( list.owned ), received( list.received ),
          slot_row( list.slot_row ), group_row( list.group_row ), groups( list.groups )
    {
    }
    // Scatter group g's row of its owner i: ownerBase(g) + i (modulo 2^64: i >= the group's first).
    KOKKOS_FORCEINLINE_FUNCTION Index ownerBase( int g ) const { return group_row( g ) - groups.start[g]; }
    // Leaves owner i's sum over its slots (and, scatter, its count of touching ones: the gather's
    // from its row, where the gather counts the rest from the slots' flags).
    KOKKOS_FORCEINLINE_FUNCTION void keep( const PartnerTerms& terms, Index base, Index i, const OwnedShare& sum,
                                           int touching ) const
    {
        if ( !terms.scatter )
        {
            owned( i ) = sum;
            return;
        }
        addToRow( received, base + i, sum.force, sum.torque, touching );
    }
    // Leaves slot s's partner term as `terms` says (scatter: into its partner's row, slot_row(s)).
    KOKKOS_FORCEINLINE_FUNCTION void leave( const PartnerTerms& terms, Index s, const ContactResult& out ) const
    {
        if ( terms.shares )
            partner( s ) = PartnerShare{ out.force_i, out.torque_j };
        if ( terms.scatter )
            addToRow( received, slot_row( s ), -out.force_i, out.torque_j, 1.0 ); // (a + (-b) = a - b, bitwise)
    }
};

// Runs body(i0, i1, base, mo, nt) over the owners in ranges of at most `chunk`: the gather's
// ranges as work items (taken dynamically where `dynamic`: each owner's sums are its own), the
// scatter's by groups, each group's ranges in order on one thread (base: the group's ownerBase).
template <class ExecSpace, class Body>
ContactCounts forOwnerRanges( const ExecSpace& space, const PairSlotViews<ExecSpace>& d, Index n_owners, Index chunk,
                              bool scatter, bool dynamic, const Body& body )
{
    ContactCounts c;
    if ( scatter )
        Kokkos::parallel_reduce(
            "rubble::ContactSolver::forces::pairs",
            Kokkos::RangePolicy<ExecSpace, Kokkos::Schedule<Kokkos::Dynamic>>( space, 0, kScatterGroups ),
            KOKKOS_LAMBDA( const int g, double& mo, Index& nt ) {
                const Index end = d.groups.start[g + 1], base = d.ownerBase( g );
                for ( Index i0 = d.groups.start[g]; i0 < end; i0 += chunk )
                    body( i0, i0 + chunk < end ? i0 + chunk : end, base, mo, nt );
            },
            Kokkos::Max<double>( c.max_overlap ), c.touching );
    else
    {
        const auto item = KOKKOS_LAMBDA( const Index k, double& mo, Index& nt )
        {
            const Index i0 = k * chunk;
            body( i0, i0 + chunk < n_owners ? i0 + chunk : n_owners, Index( 0 ), mo, nt );
        };
        const Index n_items = ( n_owners + chunk - 1 ) / chunk;
        if ( dynamic )
            Kokkos::parallel_reduce(
                "rubble::ContactSolver::forces::pairs",
                Kokkos::RangePolicy<ExecSpace, Kokkos::Schedule<Kokkos::Dynamic>>( space, 0, n_items ), item,
                Kokkos::Max<double>( c.max_overlap ), c.touching );
        else
            Kokkos::parallel_reduce( "rubble::ContactSolver::forces::pairs",
                                     Kokkos::RangePolicy<ExecSpace>( space, 0, n_items ), item,
                                     Kokkos::Max<double>( c.max_overlap ), c.touching );
    }
    return c;
}

// Pair slots: contact velocities v, w (SPEC "Integration"); springs advance by dt. Each owner's
// slots in order: it sums its own share (list.owned) and leaves the partner's per slot
// (list.partner), so the gather adds the same terms in the same order as a sum over every slot's
// force and torques would, at two thirds of the bytes per slot. On the host with vector lanes
// (kHostContactLanes > 1) the touching slots of a few owners are evaluated in batches
// (evaluatePairSlotsInLanes); else one slot at a time. The same bits either way.
template <class ExecSpace, class Model, class MemSpace = typename ExecSpace::memory_space>
ContactCounts evaluatePairSlotsOneByOne( const ExecSpace& space, const Model& model, const ParticleState<MemSpace>& p,
                                         const Kokkos::View<double* [3], MemSpace>& v,
                                         const Kokkos::View<double* [3], MemSpace>& w, PairList<ExecSpace>& list,
                                         double dt, const RankShare<MemSpace>& share, PartnerTerms terms = {} )
{
    const PairSlotViews<ExecSpace> d( p, list );
    const auto mine = share.mine;
    return forOwnerRanges(
        space, d, list.n_owners, 1, terms.scatter, false, // (ranges of one owner: i .. i + 1)
        KOKKOS_LAMBDA( const Index i, const Index, const Index base, double& mo, Index& nt ) {
            const bool own_i = isMine( mine, i );
            const Vec3 xi = load3( d.x, i ), vi = load3( v, i ), wi = load3( w, i );
            const double ri = d.r( i ), mi = d.mass( i );
            OwnedShare sum;
            int touching = 0;
            for ( Index s = d.own( i ); s < d.own( i + 1 ); ++s )
            {
                const Index j = d.sj( s );
                const Vec3 xj = load3( d.x, j );
                const double rj = d.r( j ), reach = ri + rj;
                // Certainly apart (by more than round-off: the same verdict as the overlap's sign): the
                // contact ends without the rest of its geometry (most slots of a list are apart).
                if ( norm2( xj - xi ) > reach * reach * ( 1.0 + 1e-12 ) )
                {
                    endContact( d.hist( s ), d.active, s );
                    continue;
                }
                const ContactPoint cp =
                    pairContact( xi, xj, ri, rj, mi, d.mass( j ), vi, load3( v, j ), wi, load3( w, j ) );
                evaluateSlot( model, cp, dt, d.hist( s ), d.active, s, mo, nt, own_i,
                              [&]( const ContactResult& out )
                              {
                                  sum.force += out.force_i;
                                  sum.torque += out.torque_i;
                                  ++touching;
                                  d.leave( terms, s, out );
                              } );
            }
            d.keep( terms, base, i, sum, touching );
        } );
}

// The same with the touching slots of kOwnersPerItem consecutive owners gathered into batches of W
// (ContactLanes.hpp), in slot order, so that each owner's sum and each partner's share get the same
// terms in the same order. prefetch: the histories are streamed ahead (SlotPrefetch.hpp; for a long
// list, ContactSolver decides), and with the scatter each touching slot's partner row is asked for
// as the slot enters a batch (its addition waits for the batch's law: 100k bed, 1 thread, -2%).
template <int W, class ExecSpace, class Model, class MemSpace = typename ExecSpace::memory_space>
ContactCounts evaluatePairSlotsInLanes( const ExecSpace& space, const Model& model, const ParticleState<MemSpace>& p,
                                        const Kokkos::View<double* [3], MemSpace>& v,
                                        const Kokkos::View<double* [3], MemSpace>& w, PairList<ExecSpace>& list,
                                        double dt, const RankShare<MemSpace>& share, bool sort_apart,
                                        PartnerTerms terms = {}, bool prefetch = false )
{
    constexpr int kOwnersPerItem = 64, kSortBlock = 32;
    const PairSlotViews<ExecSpace> d( p, list );
    const auto mine = share.mine;
    const auto kernel = KOKKOS_LAMBDA( const Index i0, const Index i1, const Index base, double& mo, Index& nt )
    {
        HistoryPrefetch ahead;
        OwnedShare sums[kOwnersPerItem];
        int touching[kOwnersPerItem] = {};
        PairLanes<W> b;
        Index slot[W];
        int who[W]; // the owner, from i0
        int n = 0;
        const auto flush = [&]()
        {
            evaluateLanes( model, b, n, dt );
            for ( int l = 0; l < n; ++l )
            {
                const Index s = slot[l];
                if ( !( b.out.overlap[l] > 0.0 ) )
                {
                    endContact( d.hist( s ), d.active, s );
                    continue;
                }
                ContactResult out;
                if ( b.out.exact[l] != 0.0 )
                {
                    out = b.out.get( l );
                    d.hist( s ) = b.hist.get( l );
                }
                else
                    out = model.evaluate( b.in.contact( l ), dt, d.hist( s ) );
                d.active( s ) = 1;
                if ( isMine( mine, i0 + who[l] ) )
                    ++nt;
                if ( b.out.overlap[l] > mo )
                    mo = b.out.overlap[l];
                sums[who[l]].force += out.force_i;
                sums[who[l]].torque += out.torque_i;
                ++touching[who[l]];
                d.leave( terms, s, out );
            }
            n = 0;
        };
        for ( Index i = i0; i < i1; ++i )
        {
            if ( prefetch )
                ahead.upTo( d.hist.data() + d.own( i ) ); // (the stream's next histories)
            const Vec3 xi = load3( d.x, i ), vi = load3( v, i ), wi = load3( w, i );
            const double ri = d.r( i ), mi = d.mass( i );
            // Certainly apart: as evaluatePairSlotsOneByOne.
            const auto apart = [&]( Index s )
            {
                const Index j = d.sj( s );
                const double reach = ri + d.r( j );
                return norm2( load3( d.x, j ) - xi ) > reach * reach * ( 1.0 + 1e-12 );
            };
            const auto put = [&]( Index s )
            {
                const Index j = d.sj( s );
                b.in.xi.put( n, xi );
                b.in.xj.put( n, load3( d.x, j ) );
                b.in.vi.put( n, vi );
                b.in.vj.put( n, load3( v, j ) );
                b.in.wi.put( n, wi );
                b.in.wj.put( n, load3( w, j ) );
                b.in.ri[n] = ri;
                b.in.rj[n] = d.r( j );
                b.in.mi[n] = mi;
                b.in.mj[n] = d.mass( j );
                b.hist.put( n, d.hist( s ) );
                if ( prefetch && terms.scatter ) // (the partner's row, added to when the batch is flushed)
                    prefetchLine( reinterpret_cast<std::uintptr_t>( &d.received( d.slot_row( s ), 0 ) ) );
                slot[n] = s;
                who[n] = int( i - i0 );
                if ( ++n == W )
                    flush();
            };
            if ( !sort_apart ) // most slots touch: the branch is predicted
            {
                for ( Index s = d.own( i ); s < d.own( i + 1 ); ++s )
                    if ( apart( s ) )
                        endContact( d.hist( s ), d.active, s );
                    else
                        put( s );
                continue;
            }
            // The owner's slots by blocks: first sorted into apart and near without a branch
            // (whether a slot touches is a coin toss for the branch predictor), then the apart
            // ones that touched at the last evaluation ended (the others' history is zero already:
            // not written again; ContactSolver::build marks every slot touching) and the near ones
            // put into lanes, in slot order as above.
            for ( Index s0 = d.own( i ); s0 < d.own( i + 1 ); s0 += kSortBlock )
            {
                const Index s1 = s0 + kSortBlock < d.own( i + 1 ) ? s0 + kSortBlock : d.own( i + 1 );
                Index near[kSortBlock], far[kSortBlock];
                int n_near = 0, n_far = 0;
                for ( Index s = s0; s < s1; ++s )
                {
                    const bool is_apart = apart( s );
                    const bool ended = is_apart & ( d.active( s ) != 0 );
                    near[n_near] = s;
                    far[n_far] = s;
                    n_near += is_apart ? 0 : 1;
                    n_far += ended ? 1 : 0;
                }
                for ( int k = 0; k < n_far; ++k )
                    endContact( d.hist( far[k] ), d.active, far[k] );
                for ( int k = 0; k < n_near; ++k )
                    put( near[k] );
            }
        }
        if ( n > 0 )
            flush();
        for ( Index i = i0; i < i1; ++i )
            d.keep( terms, base, i, sums[i - i0], touching[i - i0] );
    };
    // The gather's items dynamically (a bed's lower layers touch more than its top: 2 threads, 20k
    // bed, 1.59-1.69 -> 1.44-1.53 s, the same bits); on one thread statically (nothing to balance).
    return forOwnerRanges( space, d, list.n_owners, kOwnersPerItem, terms.scatter, space.concurrency() > 1, kernel );
}

template <class ExecSpace, class Model, class MemSpace = typename ExecSpace::memory_space>
ContactCounts evaluatePairSlots( const ExecSpace& space, const Model& model, const ParticleState<MemSpace>& p,
                                 const Kokkos::View<double* [3], MemSpace>& v,
                                 const Kokkos::View<double* [3], MemSpace>& w, PairList<ExecSpace>& list, double dt,
                                 const RankShare<MemSpace>& share = RankShare<MemSpace>(), bool lanes = true,
                                 bool sort_apart = true, PartnerTerms terms = {}, bool prefetch = false )
{
    constexpr bool host = std::is_same<MemSpace, Kokkos::HostSpace>::value;
    if ( !host || !share.all() )
        terms = PartnerTerms(); // (scatter: host, one rank; ForceField checks the configuration)
    list.sizeShares( terms.shares || !terms.scatter, terms.scatter );
    if constexpr ( host && kHostContactLanes > 1 )
        if ( lanes )
            return evaluatePairSlotsInLanes<kHostContactLanes>( space, model, p, v, w, list, dt, share, sort_apart,
                                                                terms, prefetch );
    return evaluatePairSlotsOneByOne( space, model, p, v, w, list, dt, share, terms );
}

// What the wall-slot kernels read and write (Views, copied into the kernels), and slot s's contact
// point for particle i at time t.
template <class ExecSpace, class MemSpace = typename ExecSpace::memory_space>
struct WallSlotViews
{
    typename ParticleState<MemSpace>::Vec3View x;
    typename ParticleState<MemSpace>::ScalarView r, mass;
    Kokkos::View<double*[3], MemSpace> v, w;
    Kokkos::View<Wall*, MemSpace> walls;
    decltype( WallList<ExecSpace>::wall ) wall_of;
    decltype( WallList<ExecSpace>::offset ) offset;
    decltype( ContactSlots<MemSpace>::hist ) hist;
    decltype( ContactSlots<MemSpace>::active ) active;
    decltype( WallList<ExecSpace>::out ) out;
    typename RankShare<MemSpace>::ParticleView listed; // (the others' particles: their ranks do them)
    bool all = true;
    Index n_listed = 0;
    double t = 0;

    WallSlotViews( const ParticleState<MemSpace>& p, const Kokkos::View<double* [3], MemSpace>& v_,
                   const Kokkos::View<double* [3], MemSpace>& w_, const Kokkos::View<Wall*, MemSpace>& walls_,
                   const WallList<ExecSpace>& list, double t_, const RankShare<MemSpace>& share )
        : x( p.x ), r( p.radius ), mass( p.mass ), v( v_ ), w( w_ ), walls( walls_ ), wall_of( list.wall ),
          offset( list.offset ), hist( list.slots.hist ), active( list.slots.active ), out( list.out ),
          listed( share.particles ), all( share.all() ), n_listed( all ? p.numOwned() : share.particles.extent( 0 ) ),
          t( t_ )
    {
    }
    KOKKOS_FORCEINLINE_FUNCTION Index particle( Index k ) const { return all ? k : listed( k ); }
    KOKKOS_FORCEINLINE_FUNCTION ContactPoint contact( Index s, Index i ) const
    {
        const Wall& wall = walls( wall_of( s ) );
        Vec3 nrm;
        double gap;
        wall.geometry( load3( x, i ), t, nrm, gap );
        return wallContact( nrm, gap, r( i ), mass( i ), load3( v, i ), load3( w, i ), wall.velocity( t ) );
    }
};

// Wall slots of the owned particles, walls at time t: one slot at a time, or (the host with vector
// lanes) the touching slots of kParticlesPerItem consecutive particles in batches of W, their
// geometry computed one by one and the law in lanes. The same bits either way.
template <class ExecSpace, class Model>
ContactCounts evaluateWallSlotsOneByOne( const ExecSpace& space, const Model& model, const WallSlotViews<ExecSpace>& d,
                                         double dt )
{
    ContactCounts c;
    Kokkos::parallel_reduce(
        "rubble::ContactSolver::forces::walls", Kokkos::RangePolicy<ExecSpace>( space, 0, d.n_listed ),
        KOKKOS_LAMBDA( const Index k, double& mo, Index& nt ) {
            const Index i = d.particle( k );
            for ( Index s = d.offset( i ); s < d.offset( i + 1 ); ++s )
                evaluateSlot( model, d.contact( s, i ), dt, d.hist( s ), d.active, s, mo, nt, true,
                              [&]( const ContactResult& out ) { d.out( s ) = out; } );
        },
        Kokkos::Max<double>( c.max_overlap ), c.touching );
    return c;
}

template <int W, class ExecSpace, class Model>
ContactCounts evaluateWallSlotsInLanes( const ExecSpace& space, const Model& model, const WallSlotViews<ExecSpace>& d,
                                        double dt )
{
    constexpr Index kParticlesPerItem = 64;
    ContactCounts c;
    const Index n_listed = d.n_listed;
    Kokkos::parallel_reduce(
        "rubble::ContactSolver::forces::walls", // (each slot's result its own: dynamically, as the pairs)
        Kokkos::RangePolicy<ExecSpace, Kokkos::Schedule<Kokkos::Dynamic>>(
            space, 0, ( n_listed + kParticlesPerItem - 1 ) / kParticlesPerItem ),
        KOKKOS_LAMBDA( const Index item, double& mo, Index& nt ) {
            const Index k0 = item * kParticlesPerItem;
            const Index k1 = k0 + kParticlesPerItem < n_listed ? k0 + kParticlesPerItem : n_listed;
            WallLanes<W> b;
            Index slot[W];
            int n = 0;
            const auto flush = [&]()
            {
                evaluateLanes( model, b, n, dt );
                for ( int l = 0; l < n; ++l )
                {
                    const Index s = slot[l];
                    if ( b.out.exact[l] != 0.0 )
                    {
                        d.out( s ) = b.out.get( l );
                        d.hist( s ) = b.hist.get( l );
                    }
                    else
                        d.out( s ) = model.evaluate( b.in.contact( l ), dt, d.hist( s ) );
                    d.active( s ) = 1;
                    ++nt;
                    if ( b.out.overlap[l] > mo )
                        mo = b.out.overlap[l];
                }
                n = 0;
            };
            for ( Index k = k0; k < k1; ++k )
            {
                const Index i = d.particle( k );
                for ( Index s = d.offset( i ); s < d.offset( i + 1 ); ++s )
                {
                    const ContactPoint cp = d.contact( s, i );
                    if ( !( cp.overlap > 0.0 ) )
                    {
                        endContact( d.hist( s ), d.active, s );
                        continue;
                    }
                    b.in.put( n, cp );
                    b.hist.put( n, d.hist( s ) );
                    slot[n] = s;
                    if ( ++n == W )
                        flush();
                }
            }
            if ( n > 0 )
                flush();
        },
        Kokkos::Max<double>( c.max_overlap ), c.touching );
    return c;
}

template <class ExecSpace, class Model, class MemSpace = typename ExecSpace::memory_space>
ContactCounts evaluateWallSlots( const ExecSpace& space, const Model& model, const ParticleState<MemSpace>& p,
                                 const Kokkos::View<double* [3], MemSpace>& v,
                                 const Kokkos::View<double* [3], MemSpace>& w,
                                 const Kokkos::View<Wall*, MemSpace>& walls, WallList<ExecSpace>& list, double t,
                                 double dt, const RankShare<MemSpace>& share = RankShare<MemSpace>(),
                                 bool lanes = true )
{
    if ( list.slots.size == 0 )
        return ContactCounts();
    const WallSlotViews<ExecSpace> d( p, v, w, walls, list, t, share );
    constexpr bool host = std::is_same<MemSpace, Kokkos::HostSpace>::value;
    if constexpr ( host && kHostContactLanes > 1 )
        if ( lanes )
            return evaluateWallSlotsInLanes<kHostContactLanes>( space, model, d, dt );
    return evaluateWallSlotsOneByOne( space, model, d, dt );
}

// Adds each owned particle's contact forces and torques to p.force, p.torque; count(k) = its contacts.
// weighed: its shares as partner are added without a branch, each weighed by its touching flag (1
// or 0), which pays on a walled bed (40% of the slots touch, a coin toss for the branch
// predictor); else only the touching ones are read (faster on a pile, where the apart ones' shares
// are then not loaded: measured, docs/performance.md); prefetch: the shares of the particle
// kPrefetchSharesAhead on are asked for ahead (SlotPrefetch.hpp; a long list). The same bits
// either way: a weighed-out share adds ±0, which leaves a sum as it is (a sum that starts at +0 is
// never -0, and x + 0 = x - 0 = x for every other x), and a share is finite (zeroed when
// allocated, then an evaluation's).
template <class ExecSpace, class MemSpace = typename ExecSpace::memory_space>
void gatherContactForces( const ExecSpace& space, const ParticleState<MemSpace>& p, const PairList<ExecSpace>& pairs,
                          const WallList<ExecSpace>& walls, const Kokkos::View<int*, MemSpace>& count,
                          const RankShare<MemSpace>& share = RankShare<MemSpace>(), bool weighed = false,
                          bool prefetch = false )
{
    auto own = pairs.own_offset;
    auto rev = pairs.rev_offset;
    auto rslots = pairs.rev_slots;
    auto active = pairs.slots.active;
    auto partner = pairs.partner;
    auto owned = pairs.owned;
    auto received = pairs.received; // (scatter: the groups' rows; else empty)
    auto group_row = pairs.group_row;
    const ScatterGroups groups = pairs.groups;
    auto extra_offset = pairs.extra_offset;
    auto extra_row = pairs.extra_row;
    const bool scattered = group_row.extent( 0 ) > 0;
    const Index n_owners = pairs.n_owners;
    auto woff = walls.offset;
    auto wactive = walls.slots.active;
    auto wout = walls.out;
    auto f = p.force;
    auto tq = p.torque;
    const auto listed = share.particles; // (the others' particles: their ranks sum them)
    const bool all = share.all();
    Kokkos::parallel_for(
        "rubble::ContactSolver::forces::gather",
        Kokkos::RangePolicy<ExecSpace>( space, 0, all ? p.numOwned() : listed.extent( 0 ) ),
        KOKKOS_LAMBDA( const Index q ) {
            const Index k = all ? q : listed( q );
            // Its own slots, summed in order (scatter: in its owner row), and what it received as
            // partner: its rows in group order (scatter), else its shares in owner id order
            // (weighed: see above).
            Vec3 fk, tk;
            int c = 0;
            if ( scattered )
            {
                // (rows ascend with the group: the other groups' rows below its owner row come first)
                const int h = groups.of( k );
                const Index own_row = group_row( h ) + ( k - groups.start[h] );
                const auto take = [&]( Index row )
                {
                    double* r = &received( row, 0 );
                    fk += Vec3( r[0], r[1], r[2] );
                    tk += Vec3( r[3], r[4], r[5] );
                    c += int( r[6] );
                    for ( int e = 0; e < 7; ++e )
                        r[e] = 0.0;
                };
                Index a = extra_offset( k );
                for ( ; a < extra_offset( k + 1 ) && extra_row( a ) < own_row; ++a )
                    take( extra_row( a ) );
                take( own_row );
                for ( ; a < extra_offset( k + 1 ); ++a )
                    take( extra_row( a ) );
            }
            else
            {
                const Index ahead = k + kPrefetchSharesAhead;
                if ( prefetch && all && ahead < n_owners )
                    for ( Index a = rev( ahead ); a < rev( ahead + 1 ); ++a )
                        prefetchLine( reinterpret_cast<std::uintptr_t>( &partner( rslots( a ) ) ) );
                fk = owned( k ).force;
                tk = owned( k ).torque;
                for ( Index s = own( k ); s < own( k + 1 ); ++s )
                    c += active( s );
                if ( weighed )
                    for ( Index a = rev( k ); a < rev( k + 1 ); ++a )
                    {
                        const Index s = rslots( a );
                        const int on = active( s );
                        const double weight = on;
                        const PartnerShare ps = partner( s );
                        fk -= weight * ps.force_i;
                        tk += weight * ps.torque_j;
                        c += on;
                    }
                else
                    for ( Index a = rev( k ); a < rev( k + 1 ); ++a )
                    {
                        const Index s = rslots( a );
                        if ( active( s ) )
                        {
                            fk -= partner( s ).force_i;
                            tk += partner( s ).torque_j;
                            ++c;
                        }
                    }
            }
            for ( Index s = woff( k ); s < woff( k + 1 ); ++s )
                if ( wactive( s ) )
                {
                    fk += wout( s ).force_i;
                    tk += wout( s ).torque_i;
                    ++c;
                }
            for ( int d = 0; d < 3; ++d )
            {
                f( k, d ) += fk[d];
                tq( k, d ) += tk[d];
            }
            count( k ) = c;
        } );
}
} // namespace rubble
