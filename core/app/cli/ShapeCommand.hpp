#pragma once
#include <cstddef>
#include <ostream>
#include <string>

namespace rubble
{
struct ShapeCommandOptions
{
    std::string file; // empty = the embedded Didymos-like shape
    std::string facets, units = "auto";
    double period_h = 2.26;        // spin period for the slopes (Didymos today)
    double density = 2100.0;       // bulk density for the slopes, kg/m^3
    std::size_t sample_facets = 0; // evaluate the slopes at about this many facets (0 = all)
    std::string output;            // HDF5 file with the per-facet slope map (empty = none)
    std::string export_obj;        // write the centred, aligned mesh as OBJ (m)
};

// `rubble shape [FILE]`: volume, D_eq, extents, principal moments and surface-slope statistics.
void runShapeCommand( const ShapeCommandOptions& o, std::ostream& os );
} // namespace rubble
