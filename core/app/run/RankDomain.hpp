#pragma once
// One rank's particles in a domain-decomposed run (contact.rank_decomposition = "domain"; issue 17,
// docs/parallel.md, "Domain decomposition"): the rank owns a Morton-contiguous share of the particles
// (RankPartition, cost = 1 + contacts) and holds copies of the other ranks' particles its own may
// touch within the neighbour skin (ghosts, after the owned ones: ParticleState's layout), found by
// RankHalo's boxes. Every step the ghosts' rows are refreshed from their owners (one all-to-all).
// When a particle of any rank would have moved half the skin since the plan, the halo is planned
// anew; when the busiest rank's cost exceeds the mean by contact.rank_rebalance_imbalance the
// partition is re-cut first and particles migrate with their springs: a pair's spring is sent to
// the ranks of both its particles (a pair across two ranks is evaluated on both, from the same
// bits), a wall's to its particle's rank.
//
// Memory: a rank holds its owned particles and ghosts, plus 12 bytes per particle of the whole
// model (which rank owns which id, kept from the last re-cut), and at a re-cut 40 bytes per
// particle gathered (id, position, cost, file order). Output and diagnostics gather every particle
// on every rank (gather(): 168 bytes per particle while a file is written).
#include "RankHalo.hpp"

#include "core/Comm.hpp"
#include "core/ParticleState.hpp"
#include "core/Snapshot.hpp"

#include <unordered_map>
#include <vector>

namespace rubble
{
class RankDomain
{
  public:
    using Exec = Kokkos::DefaultExecutionSpace;
    using Mem = Exec::memory_space;
    using State = ParticleState<Mem>;

    // skin_m: the neighbour skin the halo must cover (m); rebalance: the imbalance that re-cuts;
    // rigid_fit (no walls): the re-plan test factors out the model's best-fit rigid motion.
    RankDomain( const Comm& comm, double skin_m, double rebalance, bool rigid_fit );

    // Every rank holds `all` (the whole model, in file order): returns this rank's owned particles
    // and ghosts under a partition of equal counts (no contacts are known yet).
    State distribute( const HostState& all );
    // Collective: whether the drift of the step of length h would take a particle of some rank
    // half the skin from where the halo was planned (x + h (v + h/2 F/m): the next force position);
    // with rigid_fit, other than with the whole model's best-fit rigid motion since the plan (a
    // spinning pile keeps its halo, as its neighbour lists do: contact/RigidMotionFit.hpp).
    bool replanDue( const State& local, double h ) const;
    // Collective: whether the busiest rank's cost (1 + contacts per owned particle; counts: each
    // owned particle's contacts at the last evaluation) exceeds the mean by the rebalance factor.
    bool recutDue( const State& local, const Kokkos::View<int*, Mem>& counts ) const;
    // Collective: a new halo, with recut a new partition first and the particles migrated. pairs,
    // walls (recut only): in, this rank's touching springs; out, every spring of the pairs and
    // walls this rank holds afterwards (to seed its next list build).
    State replan( const State& local, const Kokkos::View<int*, Mem>& counts, bool recut, PairHistoryTable& pairs,
                  WallHistoryTable& walls );
    // Collective: the ghosts' rows from their owners (position, velocity, spin, force, torque...).
    void refreshGhosts( const State& local ) const;
    // Collective: every particle, in the file order, on every rank (output and diagnostics).
    HostState gather( const State& local ) const;

    // Collective: the positions, masses and radii of every particle, in the file order (the sources
    // of self-gravity: a replicated tree; 32 bytes per particle gathered at each gravity refresh,
    // into a state kept for the run: valid until the next call).
    const State& gatherSources( const State& local ) const;
    // Each local particle's (owned and ghosts) place in the file order.
    const Kokkos::View<Index*, Mem>& fileOrder() const { return _order_view; }

    Index total() const { return _n_total; }
    std::size_t recuts() const { return _recuts; }
    std::size_t plans() const { return _plans; }
    // The halo at the last plan: the ghosts of all ranks, and of the rank with most.
    std::size_t ghostsTotal() const { return _ghosts_total; }
    std::size_t ghostsMax() const { return _ghosts_max; }

  private:
    std::vector<double> ownedRows( const State& local ) const;
    std::vector<double> ownedCosts( const State& local, const Kokkos::View<int*, Mem>& counts ) const;
    State localState( const std::vector<double>& owned, const std::vector<double>& ghosts );
    void cutPartition( const std::vector<double>& owned, const std::vector<double>& cost ); // gathers, then cut
    void cut( const std::vector<double>& x, const std::vector<std::uint64_t>& ids, const std::vector<double>& cost );
    int ownerOf( double id ) const;
    Index ownedCount( const State& local ) const; // this rank's particles: the first ones of local

    const Comm& _comm;
    double _skin = 0, _rebalance = 1.05;
    bool _rigid_fit = false;
    Vec3 _fit_origin;
    Index _n_total = 0;
    std::size_t _recuts = 0, _plans = 0, _ghosts_total = 0, _ghosts_max = 0;
    std::unordered_map<ParticleId, int> _owner_of_id; // from the last re-cut
    HaloExchange _halo;
    Kokkos::View<double* [3], Mem> _x_plan;   // the owned particles' positions at the plan
    Kokkos::View<double* [3], Mem> _x_next;   // (replanDue's predicted positions)
    std::vector<double> _order;               // the owned particles' places in the file order
    std::vector<std::size_t> _owned_per_rank; // every rank's count of its own particles, from the plan
    mutable State _sources;                   // gatherSources()'s model, and its buffers
    mutable std::vector<double> _source_rows, _source_all;
    Kokkos::View<Index*, Mem> _order_view; // every local particle's
};
} // namespace rubble
