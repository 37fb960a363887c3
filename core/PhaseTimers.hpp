#pragma once
// Where a run's wall time goes, by phase (like LAMMPS's timing breakdown at the end of a run):
// each phase is timed with a fence at its end, so that on a GPU the time is the work's, not the
// launch's. Printed by `rubble run` when the loop ends; read by scripts/peer-bench.
#include <array>
#include <chrono>
#include <cstdint>
#include <string>

namespace rubble
{
enum class Phase : int
{
    ContactLists,  // cell list, neighbour and wall lists, history carried over (contact/)
    ContactForces, // the contact law on every slot and the gather into F, T
    Gravity,       // tree build and walk (or direct sum), gravity added to F
    RankExchange,  // several MPI ranks: forces exchanged each step, contacts re-shared (docs/parallel.md)
    Integration,   // the rest of a step: kicks, drift, velocity prediction, external field
    SpinControl,   // spin path and controller, T_c3 branch checkpoints
    HealthChecks,  // per-step NaN, distance and overlap checks
    Analysis,      // diagnostics rows with the shape, Voronoi and RVE analysis
    Output,        // snapshots, XDMF, checkpoints
    Count
};

const char* phaseName( Phase p );

class PhaseTimers
{
  public:
    void add( Phase p, double seconds ) { _seconds[static_cast<int>( p )] += seconds; }
    double seconds( Phase p ) const { return _seconds[static_cast<int>( p )]; }
    double total() const;
    // The table: phase, time, share of `loop_s`, and an "other" row for what no phase covers.
    std::string report( double loop_s ) const;

  private:
    std::array<double, static_cast<int>( Phase::Count )> _seconds{};
};

// Times one phase into `timers` (none: nothing is timed); fences the default execution space at the end.
class ScopedPhase
{
  public:
    ScopedPhase( PhaseTimers* timers, Phase p );
    ~ScopedPhase();
    ScopedPhase( const ScopedPhase& ) = delete;
    ScopedPhase& operator=( const ScopedPhase& ) = delete;

  private:
    PhaseTimers* _timers;
    Phase _phase;
    std::chrono::steady_clock::time_point _start;
};
} // namespace rubble
