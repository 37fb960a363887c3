#pragma once
// Shape models: closed, outward-wound triangle meshes of an asteroid (SPEC "Rubble piles").
//
// Lives in analysis/ (host code, Eigen) because both the builder (carving) and the diagnostics
// (the Voronoi boundary, "internal" particles by depth) query it; nothing here runs in kernels.
//
// Mass properties use the divergence theorem over the tetrahedra (origin, facet) — exact for the
// polyhedron: volume, centroid, and the inertia tensor of the solid at unit density.
#include "core/Types.hpp"

#include <array>
#include <string>
#include <vector>

namespace rubble
{
struct TriangleMesh
{
    std::vector<Vec3> vertices;             // m
    std::vector<std::array<int, 3>> facets; // 0-based, counter-clockwise seen from outside
    std::string source;                     // file name or "embedded ...", for messages
};

struct MassProperties
{
    double volume = 0;                              // m^3
    Vec3 centroid;                                  // m
    std::array<std::array<double, 3>, 3> inertia{}; // about the centroid, per unit density, m^5
    std::array<double, 3> moments{};                // principal moments (ascending), m^5
    std::array<Vec3, 3> axes{};                     // unit axes of moments[k] (right-handed set)
    double equivalentDiameter() const;              // D_eq = (6 V / pi)^(1/3)
};

// Checks that the mesh is a closed, consistently oriented, outward-wound 2-manifold without
// degenerate facets; throws InputError naming the source, the facet/edge and what is accepted.
// Repairs what is safe and appends a line per repair to `notes`: unreferenced vertices are
// dropped; a mesh wound consistently inward is flipped.
void validateMesh( TriangleMesh& mesh, std::vector<std::string>& notes );

MassProperties computeMassProperties( const TriangleMesh& mesh );

// Moves the centroid to the origin and rotates the principal axes onto x, y, z with the smallest
// moment along x and the largest along z (the spin axis). Returns the properties after the move.
MassProperties centreAndAlign( TriangleMesh& mesh );

// Extent (max - min) of the vertices along x, y, z, m.
Vec3 meshExtents( const TriangleMesh& mesh );
// Largest distance of a vertex from the origin, m.
double circumscribedRadius( const TriangleMesh& mesh );
double surfaceArea( const TriangleMesh& mesh );
} // namespace rubble
