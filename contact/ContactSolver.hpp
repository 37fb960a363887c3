#pragma once
// Contact detection and forces for spheres and walls (SPEC "Contact"):
//
//   build (when some particle moved more than half the skin, or the order changed):
//     hashed cell list (count -> scan -> fill; cells of 2 r_min + skin) ->
//     candidate pairs within r_i + r_j + skin, owned by the larger sphere (ties: smaller id), which
//     searches a cube of half-width 2 r_i + skin: a radius ratio of 8 costs each sphere
//     ~(r_i / r_min)^3 cells, not (r_max / r_min)^3 -> per-particle CSR (count -> scan -> fill) ->
//     reverse CSR (partner -> slots) -> wall slots -> history carried over by id pair.
//   every step: one generic kernel per slot evaluates the contact law (SpringDashpotSlider) and
//     writes the slot's force and torques; a gather sums, per particle and in a fixed order, the
//     slots it owns, those it is partner of, and its wall slots.
//
// No atomics in the force path and sorted lists, so the result does not depend on the thread
// count (bitwise). History is keyed by stable ids and never dropped: every list is sized exactly
// by its count pass and grows as needed.
#include "ContactHistory.hpp"
#include "SpringDashpotSlider.hpp"
#include "Walls.hpp"

#include "core/ParticleState.hpp"
#include "core/Snapshot.hpp"

#include <string>
#include <type_traits>
#include <vector>

namespace rubble
{
struct ContactParams
{
    ContactMaterial material;
    double skin = 0.0; // m; 0 = 0.2 r_min
    std::vector<Wall> walls;
};

struct ContactStats
{
    std::size_t candidate_pairs = 0; // slots in the neighbour list
    std::size_t pair_contacts = 0;   // touching pairs at the last evaluation
    std::size_t wall_contacts = 0;
    double max_overlap = 0.0; // m, pairs and walls
    double r_min = 0.0;       // smallest radius at the last build, m
    std::size_t builds = 0;   // neighbour-list builds so far
};

// The per-contact arrays every contact list (pairs, walls) has: key, history, whether it touched
// at the last evaluation, and the evaluated force and torques. Capacity grows, never shrinks.
template <class MemSpace>
struct ContactSlots
{
    Kokkos::View<ContactKey*, MemSpace> key;
    Kokkos::View<ContactHistory*, MemSpace> hist;
    Kokkos::View<std::uint8_t*, MemSpace> active;
    Kokkos::View<ContactResult*, MemSpace> out;
    Index size = 0;

    void resize( Index m )
    {
        if ( key.extent( 0 ) < m )
        {
            const Index cap = m + m / 2 + 16;
            auto grow = [cap]( auto& v, const char* label ) {
                v = std::decay_t<decltype( v )>(
                    Kokkos::view_alloc( Kokkos::WithoutInitializing, std::string( label ) ), cap );
            };
            grow( key, "rubble::ContactSlots::key" );
            grow( hist, "rubble::ContactSlots::hist" );
            grow( active, "rubble::ContactSlots::active" );
            grow( out, "rubble::ContactSlots::out" );
        }
        size = m;
    }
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

    // The particles were reordered or replaced: rebuild (carrying history by id) at the next call.
    void invalidate() { _valid = false; }

    const ContactStats& stats() const { return _stats; }
    const ContactMaterial& material() const { return _params.material; }
    void setMaterial( const ContactMaterial& m ) { _params.material = m; }
    const std::vector<Wall>& walls() const { return _params.walls; }
    // Contacts (pairs + walls) of each owned particle at the last evaluation.
    Kokkos::View<int*, MemSpace> contactCount() const { return _contact_count; }

    // History of the touching contacts, for checkpoints; import seeds the next build.
    PairHistoryTable exportPairHistory() const;
    WallHistoryTable exportWallHistory() const;
    void importHistory( const PairHistoryTable& pairs, const WallHistoryTable& walls );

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
    void buildCellList( const ExecSpace& space, const ParticleState<MemSpace>& p );
    void buildPairs( const ExecSpace& space, const ParticleState<MemSpace>& p );
    void buildWallSlots( const ExecSpace& space, const ParticleState<MemSpace>& p, double t );
    void carryHistory( const ExecSpace& space );
    void evaluate( const ExecSpace& space, const ParticleState<MemSpace>& p, const Vec3View& v, const Vec3View& w,
                   double t, double dt );

  private:
    ContactParams _params;
    Kokkos::View<Wall*, MemSpace> _walls;
    ContactStats _stats;
    bool _valid = false;
    bool _import_pending = false;
    Index _n_built = 0, _n_all_built = 0;
    double _skin = 0.0, _cell = 0.0;
    double _t_built = 0.0;
    Vec3View _x_built;

    // Hashed cell list over all particles (owned and ghosts).
    IndexView _bucket_offset, _bucket_particles;
    std::size_t _n_buckets = 0;

    // Pair slots: CSR by owner; slot -> (i, j); reverse CSR by partner.
    IndexView _own_offset, _slot_i, _slot_j, _rev_offset, _rev_slots;
    ContactSlots<MemSpace> _pairs;

    // Wall slots: CSR by particle.
    IndexView _wall_offset;
    Kokkos::View<int*, MemSpace> _wslot_wall;
    ContactSlots<MemSpace> _wall_slots;

    // History to carry into the next build (the previous lists, or an imported checkpoint).
    Kokkos::View<ContactKey*, MemSpace> _carry_key;
    Kokkos::View<ContactHistory*, MemSpace> _carry_hist;

    Kokkos::View<int*, MemSpace> _contact_count;
};
} // namespace rubble
