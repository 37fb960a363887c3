#pragma once
// The per-step safety checks of a run: a non-finite state, a particle beyond safety.max_distance_m
// (a numerical blow-up), the largest overlap above contact.overlap_stop_fraction, with a warning
// each time the overlap grows by a quarter above contact.overlap_warn_fraction; and the one-time note
// of a spin-up whose automatic k_N gives overlaps well above the target it was set for. The driver
// writes the failed state and throws with what check() found. Thresholds are read once.
#include "contact/ContactSolver.hpp"
#include "core/Comm.hpp"
#include "core/Config.hpp"
#include "core/ParticleState.hpp"

#include <cstdint>
#include <string>

namespace rubble
{
class RunHealth
{
  public:
    using Mem = Kokkos::DefaultExecutionSpace::memory_space;

    // r_min: the smallest radius (overlaps are fractions of it); max_distance_m: the blow-up bound.
    RunHealth( const Config& c, double r_min, double max_distance_m );

    struct Problem
    {
        std::string what;     // empty: healthy
        bool overlap = false; // the overlap limit (the advice then names k_N)
    };
    // The overlap (the contact kernels' maximum: free) every call; with scan_state also the state's
    // scan for non-finite fields and the distance bound (two reductions over the particles).
    // ranks: s holds only this rank's particles (a domain-decomposed run): the scan's centre of mass,
    // count and distance are combined over the ranks (collective), so every rank decides alike.
    Problem check( const ParticleState<Mem>& s, const ContactStats* contacts, double k_n, std::uint64_t step, double t,
                   bool scan_state = true, const Comm* ranks = nullptr );

    // The run loop scans the state on its first step, every kScanSteps steps and before it writes a
    // file (a checkpoint never holds a NaN); a blow-up is caught within kScanSteps steps.
    static constexpr std::uint64_t kScanSteps = 10;

    // Once per run, after spin_start_s: the largest overlap over 2x the automatic k_N's target
    // (the static-load estimate missed the pile's load; RCPC's core-shell contacts reached 4x).
    // Overlap ~ 1/k_N for the linear spring, hence the k_N suggested.
    void noteOverlapAboveTarget( double t, double max_overlap_m, double k_n, double spin_start_s );

    double maxDistance() const { return _max_distance; }

  private:
    double _r_min, _max_distance, _warn, _stop, _target;
    double _last_warning = 0.0;
    bool _noted = false;
};
} // namespace rubble
