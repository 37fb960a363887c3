#pragma once
// Self-gravity with a linear octree and a Barnes-Hut walk (SPEC "Gravity"), in named phases:
//   bounds -> Morton codes -> sort -> hierarchy (level by level: count -> scan -> fill) ->
//   upward pass (mass, centre of mass, traceless quadrupole about it) -> walk (tree/TreeWalk.hpp).
// The walk runs per group (a node of at most group_size particles): its particles share one
// traversal, accepting a cell when the distance d from the group's bounding box to the cell's centre of mass satisfies
// d > s/theta + delta (s: cell side, delta: distance of the centre of mass from the cell's
// geometric centre), which stays safe when the centre of mass sits near an edge. Opened leaves
// are summed directly with the same softened law as the direct path (GravityLaw).
// Everything is deterministic (ties in the sort are broken by index), so the result does not
// depend on the thread count.
#include "GravityLaw.hpp"

#include "core/Comm.hpp"
#include "core/ParticleState.hpp"

#include <vector>

namespace rubble
{
struct TreeParams
{
    double theta = 0.5;  // opening angle
    int leaf_size = 16;  // particles per bucket (at most, except at the deepest level)
    int group_size = 64; // particles per walk group (at most; at least leaf_size): they share one traversal
};

struct TreeStats
{
    std::size_t nodes = 0, leaves = 0, groups = 0;
    int depth = 0;
    double interactions = 0;  // particle-particle + particle-cell interactions of the last walk
    double build_seconds = 0; // sort + hierarchy + upward pass of the last evaluation (fenced)
    double walk_seconds = 0;
};

template <class ExecSpace>
class TreeGravity
{
  public:
    using MemSpace = typename ExecSpace::memory_space;
    using Vec3View = Kokkos::View<double* [3], MemSpace>;
    using ScalarView = Kokkos::View<double*, MemSpace>;
    using IndexView = Kokkos::View<Index*, MemSpace>;

    explicit TreeGravity( const TreeParams& params = TreeParams{}, const GravityLaw& law = GravityLaw{} )
        : _params( params ), _law( law )
    {
    }

    // acc(i), phi(i) for every owned particle due to all particles (owned and ghosts).
    void compute( const ExecSpace& space, const ParticleState<MemSpace>& p, const Vec3View& acc,
                  const ScalarView& phi );

    // Several ranks with the same particles (docs/parallel.md): each builds the same tree, walks the
    // groups of its share of the Morton order (equal particle counts) and the accelerations and
    // potentials are gathered, so every rank ends with every particle's, the same bits as one rank.
    void setComm( const Comm* comm ) { _comm = comm; }

    const TreeStats& stats() const { return _stats; }
    const TreeParams& params() const { return _params; }

  public: // phases (public for nvcc's extended lambdas)
    void sortByMorton( const ExecSpace& space, const ParticleState<MemSpace>& p );
    void buildHierarchy( const ExecSpace& space );
    void upwardPass( const ExecSpace& space );
    void walk( const ExecSpace& space, const ParticleState<MemSpace>& p, const Vec3View& acc, const ScalarView& phi );

  private:
    TreeParams _params;
    GravityLaw _law;
    TreeStats _stats;
    double _lo[3] = { 0, 0, 0 }, _side = 1.0;
    Index _n = 0;
    // Particles in Morton order.
    Kokkos::View<std::uint64_t*, MemSpace> _code;
    IndexView _order;    // sorted slot -> particle index
    Vec3View _xs;        // sorted positions
    ScalarView _ms, _rs; // sorted masses, radii
    // Nodes, level by level (level l occupies [_level_offset[l], _level_offset[l+1])).
    std::vector<Index> _level_offset;
    IndexView _begin, _end, _first_child, _n_children;
    Kokkos::View<int*, MemSpace> _level;
    Kokkos::View<std::uint64_t*, MemSpace> _prefix;
    ScalarView _mass, _delta;
    Vec3View _com;
    Kokkos::View<double* [6], MemSpace> _quad; // xx, yy, zz, xy, xz, yz
    IndexView _groups;                         // walk groups (nodes), in node order
    const Comm* _comm = nullptr;
    mutable std::vector<double> _gather_rows;

  public:
    // This rank's groups and the sorted-slot range [first, last) of every rank (size + 1 entries).
    IndexView rankGroups( std::vector<std::size_t>& slot_offset ) const;
    void gatherSorted( const Vec3View& acc_s, const ScalarView& phi_s, const std::vector<std::size_t>& offset ) const;
};
} // namespace rubble
