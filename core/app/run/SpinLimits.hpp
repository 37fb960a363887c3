#pragma once
// The first two critical spin limits of a spin-up run from its diagnostics table (SPEC "Critical
// spin limits"; paper Sec. 3.1-3.2):
//   T_c1: first row where |b/a - (b/a)_0| > 0.01 or |c/a - (c/a)_0| > 0.01,
//   T_c2: first row where |eta_B - eta_B,0| > 0.001,
// with the reference values taken at the start of the spin-up (t = spin.time_start_s, the end of
// the settling at T_start). Each limit reports the time, the prescribed period and what crossed.
#include "analysis/CriticalLimits.hpp"
#include "core/Config.hpp"

#include <cmath>
#include <string>
#include <vector>

namespace rubble
{
struct SpinLimit
{
    bool reached = false;
    double time_s = 0, period_h = 0, value = 0, reference = 0;
    std::string quantity; // "b_over_a", "c_over_a", "eta_b"
};

struct SpinLimits
{
    SpinLimit c1, c2;
    double reference_time_s = 0;
};

SpinLimits findSpinLimits( const std::vector<double>& t, const std::vector<double>& period_h,
                           const std::vector<double>& ba, const std::vector<double>& ca, const std::vector<double>& eta,
                           double t_reference, double axis_tol = 0.01, double packing_tol = 0.001 );

// The creep test (analysis/CriticalLimits) over the rows of a diagnostics table from hold_from_s
// on, with the held period, the hold's length and whether the body disrupted during it.
struct HoldCreep
{
    CreepVerdict verdict;
    bool disrupted = false;
    double period_h = 0, duration_s = 0;
    double lift_off_s = NAN; // liftOffTime over the hold (NaN: none, or no max_distance_m column)
};
HoldCreep holdCreepTest( const std::string& diagnostics_file, double hold_from_s,
                         const CreepTestOptions& options = CreepTestOptions() );

// Reads the table and prints "T_c1 = ... h at t = ... s (b/a ...)" lines (or "not reached"); for a
// hold run (spin.hold_from_s >= 0) also the creep test over the hold (analysis/CriticalLimits).
std::string spinLimitsReport( const std::string& diagnostics_file, const Config& config );
} // namespace rubble
