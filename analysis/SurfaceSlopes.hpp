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
    std::vector<double> slope_deg;  // per facet (NaN where not evaluated: SlopeOptions::sample_facets)
    std::vector<double> g_eff_m_s2; // |g_eff| per facet
    std::vector<double> area_m2;    // per facet (for area-weighted statistics)
    std::vector<Vec3> centroid;     // per facet, m
    double period_h = 0, bulk_density = 0;
    std::size_t evaluated = 0; // facets evaluated
    // Area-weighted statistics.
    double mean_deg = 0, median_deg = 0, p90_deg = 0, max_deg = 0;
    double area_fraction_above_30 = 0, area_fraction_above_45 = 0, area_fraction_above_90 = 0;
};

struct SlopeOptions
{
    // Evaluate at about this many facets (every k-th, the same ones each time; 0 = all): the
    // exact field costs O(F) per facet, O(F^2) for all (40,000 facets ~3 min on 2 cores), and a
    // few thousand facets spread over the surface give the area-weighted statistics to ~1%.
    // The facets not evaluated get NaN in the map and do not enter the statistics.
    std::size_t sample_facets = 0;
    // Progress lines (facets done, elapsed, ETA) on stderr, every this many wall seconds (0: none).
    double progress_interval_s = 0;
};

// period_h = 0: no spin. The mesh should be centred and aligned (centreAndAlign).
SlopeMap computeSlopes( const TriangleMesh& mesh, double bulk_density_kg_m3, double period_h,
                        const SlopeOptions& options = SlopeOptions() );

// Histogram in bins of bin_deg (area fraction per bin), from 0 to 180 deg.
std::vector<double> slopeHistogram( const SlopeMap& s, double bin_deg );
} // namespace rubble
