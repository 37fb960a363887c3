#pragma once
// Contact detection and forces for spheres and walls (SPEC "Contact"), the solver that runs the
// rooms of contact/:
//
//   build (when two particles may have approached by the skin, or the order changed; without walls,
//   by their motion other than the pile's best-fit rigid motion, RigidMotionFit.hpp, and with a
//   clearance for the spheres that left the pile, FlyerClearance.hpp):
//     CellList (hashed cells of 2 r_min + skin; coarser levels for a mixture) -> PairList (candidate
//     pairs, CSR by owner and reverse CSR by partner; NeighbourList.hpp) -> WallList (particle-wall
//     slots) -> history carried over by id pair (ContactHistoryStore).
//   every step: the generic kernels of ContactForces.hpp, templated on the contact model
//     (SpringDashpotSlider), write each slot's force and torques, and the gather sums them per
//     particle in a fixed order.
//
// No atomics in the force path and sorted lists, so the result does not depend on the thread
// count (bitwise). History is keyed by stable ids and never dropped: every list is sized exactly
// by its count pass and grows as needed.
#include "CellList.hpp"
#include "ContactForces.hpp"
#include "ContactHistoryStore.hpp"
#include "FlyerClearance.hpp"
#include "NeighbourList.hpp"
#include "RigidMotionFit.hpp"
#include "SpringDashpotSlider.hpp"
#include "WallList.hpp"
#include "Walls.hpp"

#include "core/ParticleState.hpp"
#include "core/PhaseTimers.hpp"
#include "core/Snapshot.hpp"

#include <string>
#include <vector>

namespace rubble
{
struct ContactParams
{
    ContactMaterial material;
    double skin = 0.0;            // m; 0 = 0.2 r_min
    long rebuild_every_steps = 0; // also rebuild after this many evaluations (0: by displacement only)
    std::vector<Wall> walls;
    // Pair contacts in batches of vector lanes where the build has them (ContactLanes.hpp); false:
    // one by one. The same bits either way (contact.lanes; for tests and A/B timings).
    bool lanes = true;
    // The lanes and the gather prefetch a long list's histories and shares (SlotPrefetch.hpp: above
    // kPrefetchHistoriesAboveBytes); true: however short (tests). No change in the bits.
    bool prefetch_any_size = false;
    // How each particle's force is summed (contact.force_sum; ContactForces.hpp "Force sums"):
    // false = the gather, true = the partner terms scattered into the rows of fixed owner groups
    // (faster on large beds). Either gives the same bits for every thread count.
    bool scatter = false;
    // Scatter: also keep each slot's partner share, which exportPairForces reads (the RVE stress
    // analysis). The gather always keeps them.
    bool keep_pair_forces = true;
};

struct ContactStats
{
    std::size_t candidate_pairs = 0; // slots in the neighbour list
    std::size_t pair_contacts = 0;   // touching pairs at the last evaluation
    std::size_t wall_contacts = 0;
    double max_overlap = 0.0; // m, pairs and walls
    double r_min = 0.0;       // smallest radius at the last build, m
    std::size_t builds = 0;   // neighbour-list builds so far
    std::size_t flyers = 0;   // flyers of the last build's clearance test (FlyerClearance.hpp)
};

template <class ExecSpace>
class ContactSolver
{
  public:
    using MemSpace = typename ExecSpace::memory_space;
    using Vec3View = Kokkos::View<double* [3], MemSpace>;
    using IndexView = Kokkos::View<Index*, MemSpace>;

    explicit ContactSolver( const ContactParams& params );

    // Adds contact forces and torques to p.force and p.torque (owned particles), with the contact
    // velocities v, w (the predicted velocities of SPEC "Integration"), walls at time t. Springs
    // advance by dt (pass 0 for an evaluation that does not advance time).
    void addForces( const ExecSpace& space, const ParticleState<MemSpace>& p, const Vec3View& v, const Vec3View& w,
                    double t, double dt );

    // Time list builds and force evaluation into these (null: untimed).
    void setTimers( PhaseTimers* timers ) { _timers = timers; }

    // The particles were reordered or replaced: rebuild (carrying history by id) at the next call.
    void invalidate() { _valid = false; }

    // Several ranks (docs/parallel.md): evaluate and gather only the contacts of the particles with
    // mine(i) != 0 (ContactForces.hpp); an empty View restores "every particle".
    void setOwnedMask( const Kokkos::View<std::uint8_t*, MemSpace>& mine );

    const ContactStats& stats() const { return _stats; }
    const ContactMaterial& material() const { return _params.material; }
    void setMaterial( const ContactMaterial& m ) { _params.material = m; }
    // Whether exportPairForces will be called (with contact.force_sum = "scatter" the shares it
    // reads are otherwise not written).
    void keepPairForces( bool keep ) { _params.keep_pair_forces = keep; }
    const std::vector<Wall>& walls() const { return _params.walls; }
    // The ids of the particles of the last list build (the indices of exportPairForces).
    Kokkos::View<ParticleId*, MemSpace> particleIds() const { return _pairs.built_id; }
    // Contacts (pairs + walls) of each owned particle at the last evaluation.
    Kokkos::View<int*, MemSpace> contactCount() const { return _contact_count; }

    // History of the touching contacts, for checkpoints; import seeds the next build.
    PairHistoryBlocks exportPairHistoryBlocks() const; // the same rows, a block at a time (one rank)
    PairHistoryTable exportPairHistory() const;
    WallHistoryTable exportWallHistory() const;
    void importHistory( const PairHistoryTable& pairs, const WallHistoryTable& walls );
    // The scatter's owner groups (NeighbourList.hpp ScatterGroups: chosen at the run's first scatter
    // evaluation, then kept), for checkpoints: kScatterGroups + 1 first owners, or none where not
    // chosen yet. A resumed run sets them before its first evaluation, so that its sums are the
    // uninterrupted run's (bitwise); `source` names where they came from in the error for a set that
    // is not ascending from 0.
    std::vector<double> scatterGroups() const;
    void setScatterGroups( const std::vector<double>& starts, const std::string& source );

    // Touching pairs at the last evaluation: local indices (i, j) and the contact force on i, in a
    // fixed order (by id pair), for stress analysis.
    struct PairForceTable
    {
        std::vector<Index> i, j;
        std::vector<double> force_i; // 3 per pair
    };
    PairForceTable exportPairForces() const;

    // The history of one pair (by ids), for tests; false if the pair is not in contact.
    bool findPairHistory( ParticleId a, ParticleId b, ContactHistory& h ) const;

  public: // phases (public: nvcc's extended lambdas may not live in private member functions)
    bool needsRebuild( const ExecSpace& space, const ParticleState<MemSpace>& p, double t );
    void build( const ExecSpace& space, const ParticleState<MemSpace>& p, double t );

  private:
    ContactParams _params;
    PhaseTimers* _timers = nullptr;
    Kokkos::View<Wall*, MemSpace> _walls;
    ContactStats _stats;
    // Whether fewer than half of the pair slots touched at the last evaluation. Where so, the host
    // lanes sort each owner's slots into apart and near first (whether a slot touches is then a
    // coin toss for the branch predictor) and the gather weighs every partner share instead of
    // branching; where most touch (a pile) both would be passes for nothing. Measured: the walled
    // 20k bed (42%) gains, a PP1 pile (55%) and the HCP piles lose (docs/performance.md).
    bool fewSlotsTouch() const { return 2 * _stats.pair_contacts < _stats.candidate_pairs; }
    bool _valid = false;
    Index _n_built = 0, _n_all_built = 0;
    double _t_built = 0.0;
    long _evaluations_since_build = 0;
    Vec3View _x_built;
    RigidMotionFit<ExecSpace> _fit; // the rebuild test's rigid motion since the build
    RigidMotion _motion;            // the last test's fit (the next build chooses flyers by it)
    bool _have_motion = false;
    FlyerClearance<ExecSpace> _flyers; // the test's clearance of spheres that left the pile

    CellList<ExecSpace> _cells;
    PairList<ExecSpace> _pairs;
    WallList<ExecSpace> _wall_list;
    ContactHistoryStore<ExecSpace> _history;
    Kokkos::View<int*, MemSpace> _contact_count;
    RankShare<MemSpace> _share; // empty mask: every particle is this rank's
};
} // namespace rubble
