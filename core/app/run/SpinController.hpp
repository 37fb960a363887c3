#pragma once
// Holds a rubble pile's spin on its prescribed path (SPEC "Spin-up path"; paper Sec. 2.3.4).
//
// Main body: every particle at the start; a particle farther from the main body's centre of mass
// than spin.shed_distance_factor x the initial radius of the body has been shed and stays shed
// (it is then left alone: no correction).
// Every step (after the kick-drift-kick): the main body's angular velocity w = I^-1 L about its
// centre of mass is replaced by Omega(t) e3, e3 the principal axis of largest moment (sign kept
// continuous), by adding the rigid rotation dw = Omega e3 - w to its particles' velocities and
// spins. This holds the period on the path and the spin axis on the principal axis.
// The body frame (the shape model's orientation, for the Voronoi boundary and the depth of
// particles) turns with the imposed rotation: R <- Rot(Omega e3 dt) R.
// Disruption (paper's footnote 6: packing and axis ratios collapse): at a diagnostics pass, the
// main body's b/a or c/a (of its inertia ellipsoid, shed particles excluded: one sphere lifting off
// stretches the whole system's extent a, not this) more than spin.disruption_axis_drop below, or eta_B more than
// spin.disruption_packing_drop below, their values at the start of the run. From then on the controller stops
// correcting and the body evolves freely. All of this state is in the checkpoint (module "spin_controller").
#include "SpinPath.hpp"

#include "core/Comm.hpp"
#include "core/Config.hpp"
#include "core/Snapshot.hpp"
#include "kernels/RigidBody.hpp" // BodySums

#include <array>
#include <string>

namespace rubble
{
class SpinController
{
  public:
    using Exec = Kokkos::DefaultExecutionSpace;
    using Mem = Exec::memory_space;
    using State = ParticleState<Mem>;

    SpinController( const Config& config, const HostState& initial );

    // A domain-decomposed run (RankDomain; docs/parallel.md): apply() gets a rank's state, whose
    // first n_owned particles are its own, order(i) their places in the file order. The membership
    // stays the whole model's, in the file order (members(), the checkpoint), and the body's sums
    // are combined over the ranks: the same to round-off as one rank, not the same bits (the sums
    // are added in another order). Call again whenever the rank's particles change.
    void setDomain( const Comm& comm, const Kokkos::View<Index*, Mem>& order, Index n_owned );

    // Sets the main body on the path at time t (after a step of length dt; dt = 0 at the start).
    void apply( const State& p, double t, double dt );

    // Disruption test at a diagnostics row (NaN values are ignored); has_packing: eta_b was
    // measured at this row (the first such row sets the packing reference).
    void observe( double t, double b_over_a, double c_over_a, double eta_b, bool has_packing );
    // The same from the particles (host copy h): global disruption is the main body's collapse, so
    // its axis ratios are those of the main body's equivalent inertia ellipsoid, without the
    // particles it shed (one sphere lifting off a tip stretches the whole system's extent a, the
    // diagnostics' b/a, but not this).
    void observe( double t, const HostState& h, double eta_b, bool has_packing );

    const SpinPath& path() const { return _path; }
    double targetPeriodHours( double t ) const { return _path.periodHours( t ); }
    double measuredPeriodHours() const { return _measured_period_h; }
    Vec3 centre() const { return _centre; }
    Vec3 spinAxis() const { return _axis; }
    const std::array<double, 9>& bodyRotation() const { return _rotation; } // x_lab = c + R x_body
    Kokkos::View<const std::uint8_t*, Mem> members() const { return _member; }
    Index mainBodyParticles() const { return _n_members; }
    bool disrupted() const { return _disrupted; }
    double disruptionTime() const { return _t_disrupted; }
    const std::string& disruptionReason() const { return _reason; }

    void saveTo( CheckpointState& c, const HostState& h ) const;
    void restoreFrom( const CheckpointState& c, const HostState& h );

  private:
    BodySums sumDomainMembers( const State& p ) const; // the members' BodySums over all ranks
    void measure( const BodySums& sums );              // centre, axis and spin from them
    Index updateDomainMembership( const State& p );
    State ownParticles( const State& p ) const;
    const Comm* _ranks = nullptr;           // a domain-decomposed run
    Kokkos::View<Index*, Mem> _order;       // (its particles' file order)
    Kokkos::View<std::uint8_t*, Mem> _mine; // the membership of its particles
    Index _n_mine = 0;                      // its members
    SpinPath _path;
    double _shed_radius = 0, _axis_drop = 0.1, _packing_drop = 0.02;
    Kokkos::View<std::uint8_t*, Mem> _member;
    Index _n_members = 0;
    Vec3 _centre, _axis{ 0, 0, 1 }, _omega_measured;
    std::array<double, 9> _rotation{ 1, 0, 0, 0, 1, 0, 0, 0, 1 };
    double _measured_period_h = 0;
    bool _disrupted = false, _have_reference = false, _have_eta_reference = false;
    double _t_disrupted = -1, _ref_ba = 0, _ref_ca = 0, _ref_eta = 0;
    std::string _reason;
};
} // namespace rubble
