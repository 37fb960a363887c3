#pragma once
// The columns of diagnostics.h5, declared once: each column's name, unit, documentation and how its
// value is read from the quantities of one row (issue 16: the row used to be 41 positional values
// that had to match a separate list of names by order). docs/file-formats.md lists them.
#include "GranularDiagnostics.hpp"

#include "analysis/PrincipalAxes.hpp"
#include "core/TimeSeries.hpp"
#include "kernels/Reductions.hpp"

#include <cstdint>
#include <vector>

namespace rubble
{
struct ContactStats;
class SpinController;

// What one diagnostics row is computed from (null pointers: no contacts, no spin-up).
struct DiagnosticsInput
{
    double time_s = 0;
    std::uint64_t step = 0;
    Moments moments;
    double potential_energy_J = 0;
    double max_distance_m = 0;
    PrincipalAxes axes;
    const ContactStats* contacts = nullptr;
    Index n_particles = 0;
    double r_min_m = 0;
    const SpinController* spin = nullptr;
    GranularRow granular; // NaN where the row has no analysis pass
};

struct DiagnosticsColumn
{
    const char* name;
    const char* unit;
    const char* doc;
    double ( *value )( const DiagnosticsInput& );
};

const std::vector<DiagnosticsColumn>& diagnosticsTable();
std::vector<TimeSeriesColumn> diagnosticColumns();               // the names, units and docs, in order
std::vector<double> diagnosticsRow( const DiagnosticsInput& d ); // the values, in the same order
} // namespace rubble
