#pragma once
// Whether a closed, consistently wound triangle mesh is one simple surface (issue 15 item 11: two
// overlapping bodies passed validation with the volume counted twice):
//  - its connected components (facets joined through shared edges);
//  - a pair of facets that cross each other (non-adjacent triangles whose interiors intersect).
#include "ShapeModel.hpp"

#include <cstddef>
#include <utility>
#include <vector>

namespace rubble
{
// Component index (0, 1, ...) of each facet, facets joined when they share an edge; `count`
// receives the number of components.
std::vector<int> meshComponents( const TriangleMesh& mesh, int& count );

// The first pair of facets (0-based, by the lower index) that share no vertex and whose triangles
// intersect; {-1, -1} when there is none. Facets are binned on a uniform grid of their bounding
// boxes, so the cost is about linear in the facet count for a regular mesh.
std::pair<long, long> firstCrossingFacets( const TriangleMesh& mesh );

// Whether the segment p-q crosses the interior of the triangle (a, b, c) (Moller-Trumbore, with
// the end points and the triangle's rim excluded by a relative tolerance).
bool segmentCrossesTriangle( const Vec3& p, const Vec3& q, const Vec3& a, const Vec3& b, const Vec3& c );
} // namespace rubble
