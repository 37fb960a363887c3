#pragma once
// Everything that makes forces in a run: self-gravity (optionally refreshed every k steps), a
// uniform external field, and contacts with particles and walls, assembled from the configuration.
// Owns their state, exports it to checkpoints and restores it, so a resumed run is bitwise the same.
//
// On several MPI ranks (docs/parallel.md) every rank holds every particle; the ranks share out the
// work (gravity targets by the tree's Morton order, contacts by RankPartition) and exchange the
// results, so that every rank ends a compute() with every particle's force and torque: the same
// bits as one rank.
#include "RankDomain.hpp"
#include "RankPartition.hpp"

#include "analysis/GranularStress.hpp"
#include "contact/ContactSolver.hpp"
#include "contact/StiffnessAdvisor.hpp"
#include "core/Config.hpp"
#include "core/Snapshot.hpp"
#include "tree/TreeGravity.hpp"

#include <memory>
#include <string>

namespace rubble
{
class ForceField
{
  public:
    using Exec = Kokkos::DefaultExecutionSpace;
    using Mem = Exec::memory_space;
    using State = ParticleState<Mem>;

    // Chooses k_N (unless given) for the initial particles; `log` receives what was chosen and why.
    ForceField( const Config& config, const HostState& initial, std::string& log );

    // F_{n+1}, T_{n+1} at time t for the step of length dt (dt = 0: initial forces, springs do not
    // advance). step is the number of the step whose end these forces belong to.
    void compute( const State& p, double t, double dt, std::uint64_t step );
    // The first half of a leapfrog step of length dt and the forces at its end, t: kick(dt/2),
    // drift(dt) and what compute() does, with the kick, the drift, the predicted velocities and the
    // zeroing in one pass (kernels/Leapfrog.hpp kickDriftPredict; the same bits as kick, drift,
    // compute). The caller ends the step with kick(dt/2), or leaves that kick pending and passes it
    // to the next step as pending_dt_half (kickDriftPredict applies it first: the same bits).
    void kickDriftAndCompute( const State& p, double t, double dt, std::uint64_t step, double pending_dt_half = 0.0 );
    // The step's closing kick(dt_half) (kernels/Leapfrog.hpp kick), compiled here with the first
    // half's vector flags (core/app/run/CMakeLists.txt).
    void kick( const State& p, double dt_half ) const;
    // Time contacts and gravity by phase into these (null: untimed; core/PhaseTimers).
    void setTimers( PhaseTimers* timers );

    // A time step that resolves both gravity and contacts, with its reason.
    double suggestedTimeStep( const HostState& initial, std::string& reason ) const;
    // The run's time step: with gravity.refresh_s, the steps between gravity evaluations follow from
    // it. Returns a line saying so (empty when gravity.refresh_steps is used as given).
    std::string setTimeStep( double dt );
    int gravityRefreshSteps() const { return _refresh; }

    double potentialEnergy( const State& p ) const; // of the last gravity evaluation
    bool hasContacts() const { return static_cast<bool>( _contacts ); }
    // Whether the contact lists hold this state's contacts: false after a restore until the first
    // step (the checkpoint keeps the history, not the per-particle counts and pair forces).
    bool contactsEvaluated( Index n ) const
    {
        return _contacts && ( _domain ? _evaluated : contactCount().extent( 0 ) >= std::size_t( n ) );
    }
    const ContactStats* contactStats() const
    {
        return _contacts ? ( _comm || _domain ? &_stats_all : &_contacts->stats() ) : nullptr;
    }

    // A domain-decomposed run (contact.rank_decomposition = "domain" on several ranks; RankDomain):
    // the state passed in is a rank's owned particles then its ghosts, all counted as owned
    // (ParticleState::withGhostsAsOwned); only the first n_owned are this rank's. The statistics
    // are the sums over the ranks; contactCount() and pairForces() are the whole model's, in the
    // file order (gathered: for the analysis), localContactCount() this rank's, per local particle.
    bool domainDecomposed() const { return _domain != nullptr; }
    // domain: the rank's particles (self-gravity reads their file order and gathers the sources).
    void setDomainShare( const RankDomain& domain, Index n_owned, Index n_local );
    // The neighbour skin the halo must cover (m), for the smallest radius of the model.
    double contactSkin( double r_min ) const { return _skin > 0 ? _skin : 0.2 * r_min; }
    double rankRebalance() const { return _rebalance; }
    std::size_t wallCount() const { return _contacts ? _contacts->walls().size() : 0; }
    // This rank's touching springs (for a migration) and the springs of its pairs after it.
    void exportHistory( PairHistoryTable& pairs, WallHistoryTable& walls ) const;
    void importHistory( const PairHistoryTable& pairs, const WallHistoryTable& walls );
    Kokkos::View<int*, Mem> contactCount() const;
    Kokkos::View<int*, Mem> localContactCount() const;
    // Touching pairs of the last evaluation with the contact force on i (host copy).
    std::vector<PairForce> pairForces() const;
    // Whether pairForces will be called (the analysis): with contact.force_sum = "scatter" the
    // per-pair forces are otherwise not kept.
    void keepPairForces( bool keep )
    {
        if ( _contacts )
            _contacts->keepPairForces( keep );
    }
    double kN() const { return _k_n; }
    // contact.calibrate_stiffness_at_s: where k_N is automatic and `overlap` (the largest measured,
    // a fraction of the smallest radius) exceeds contact.overlap_target_fraction, raises k_N by
    // overlap / target (overlap ~ 1/k_N at a static load; the damping follows, the contact time step
    // shrinks as k_N^-1/2). Returns the factor applied (1: none).
    double calibrateStiffness( double overlap );
    double overlapTarget() const { return _overlap_target; }
    double stiffnessCalibrationTime() const { return _calibrate_at_s; } // contact.calibrate_stiffness_at_s
    bool kNAutomatic() const { return _k_n_auto; } // k_N from the load estimate (contact.k_n_N_m = 0)

    void saveTo( CheckpointState& c ) const;
    void restoreFrom( const CheckpointState& c, const State& p, const std::string& path );

  private:
    // compute() after the forces were zeroed and the velocities predicted.
    void addForces( const State& p, double t, double dt, std::uint64_t step );
    void evaluateGravity( const State& p );
    // Several ranks: the contact partition at a list rebuild, and the exchange after the forces.
    void shareContacts( const State& p, double t );
    void exchangeForces( const State& p );
    void gatherHistory( const Comm& comm, PairHistoryTable& pairs, WallHistoryTable& walls ) const;
    std::vector<PairForce> mergePairForces( const ContactSolver<Exec>::PairForceTable& t ) const;
    std::vector<PairForce> gatherPairForces( const ContactSolver<Exec>::PairForceTable& t ) const;
    bool _evaluated = false; // a domain-decomposed run: contacts evaluated since the start or restore
    void combineDomainStats();
    const Comm* _comm = nullptr;        // several ranks sharing a replicated state; null on one
    const Comm* _domain = nullptr;      // several ranks of a domain-decomposed run; null otherwise
    const RankDomain* _ranks = nullptr; // (its particles; the gravity field is kept in the file order)
    double _skin = 0.0;                 // contact.skin_m (0: 0.2 r_min)
    RankPartition _partition;
    bool _partitioned = false;
    double _rebalance = 1.05;
    Kokkos::View<std::uint8_t*, Mem> _mine;
    mutable Kokkos::View<int*, Mem> _count_all; // contacts per particle, every rank's
    ContactStats _stats_all;
    std::vector<std::uint64_t> _ids_host; // particle ids (the one-rank order of the pair forces)
    PhaseTimers* _timers = nullptr;
    bool _self_gravity = true;
    int _refresh = 1;
    double _refresh_s = 0.0; // gravity.refresh_s
    Vec3 _g_ext;
    double _g_ramp = 0.0;
    double _k_n = 0.0, _contact_dt = 0.0, _overlap_target = 0.0, _calibrate_at_s = 0.0;
    bool _k_n_auto = true;
    std::unique_ptr<ContactSolver<Exec>> _contacts;
    std::unique_ptr<TreeGravity<Exec>> _tree; // null: direct summation
    Kokkos::View<double*[3], Mem> _acc, _v_pred, _w_pred;
    Kokkos::View<double*, Mem> _phi;
};
} // namespace rubble
