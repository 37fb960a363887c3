#pragma once
// Surface slopes of a spinning shape model (the paper's Fig. 2): at each facet centroid, the angle
// between the inward facet normal -n and the effective gravity g_eff = g_poly + w^2 (x, y, 0)
// (exact constant-density polyhedron gravity plus the centrifugal term of a spin about +z, the
// largest-moment axis of an aligned model). 0 deg = level ground; > 90 deg = overhanging pull.
#include "ShapeModel.hpp"

#include <string>
#include <vector>

namespace rubble
{
struct SlopeMap
{
    std::vector<double> slope_deg;  // per facet
    std::vector<double> g_eff_m_s2; // |g_eff| per facet
    std::vector<double> area_m2;    // per facet (for area-weighted statistics)
    std::vector<Vec3> centroid;     // per facet, m
    double period_h = 0, bulk_density = 0;
    // Area-weighted statistics.
    double mean_deg = 0, median_deg = 0, p90_deg = 0, max_deg = 0;
    double area_fraction_above_30 = 0, area_fraction_above_45 = 0, area_fraction_above_90 = 0;
};

// period_h = 0: no spin. The mesh should be centred and aligned (centreAndAlign).
SlopeMap computeSlopes( const TriangleMesh& mesh, double bulk_density_kg_m3, double period_h );

// Histogram in bins of bin_deg (area fraction per bin), from 0 to 180 deg.
std::vector<double> slopeHistogram( const SlopeMap& s, double bin_deg );
} // namespace rubble
