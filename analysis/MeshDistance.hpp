#pragma once
// Signed distance to a closed triangle mesh and the point-inside test built on it.
//
// A bounding-volume hierarchy over the facets (median splits, 4 facets per leaf) finds the closest
// surface point in O(log F); the sign comes from the angle-weighted pseudonormal of the closest
// feature (face, edge or vertex; Baerentzen & Aanaes 2005), which is exact for a closed, consistently
// wound mesh — no ray parity, so no trouble with rays grazing edges. Negative = inside.
#include "ShapeModel.hpp"

#include <vector>

namespace rubble
{
class MeshDistance
{
  public:
    explicit MeshDistance( const TriangleMesh& mesh ); // mesh must have passed validateMesh

    double signedDistance( const Vec3& p ) const;
    // Signed distance, with the nearest surface point and the outward unit normal there (the
    // pseudonormal of the nearest feature, normalised).
    double closestPoint( const Vec3& p, Vec3& point, Vec3& normal ) const;
    bool contains( const Vec3& p ) const { return signedDistance( p ) < 0.0; }
    // Depth below the surface (positive inside, negative outside).
    double depth( const Vec3& p ) const { return -signedDistance( p ); }

  private:
    struct Node
    {
        Vec3 lo, hi;
        int left = -1, right = -1; // children, or -1 for a leaf
        int begin = 0, end = 0;    // leaf facets in _order
    };
    int build( int begin, int end );
    std::vector<Vec3> _v;
    std::vector<std::array<int, 3>> _f;
    std::vector<Vec3> _face_n;                // unit face normals
    std::vector<std::array<Vec3, 3>> _edge_n; // pseudonormal of edge k (vertex k -> k+1) of each face
    std::vector<Vec3> _vertex_n;              // angle-weighted vertex pseudonormals
    std::vector<int> _order;
    std::vector<Vec3> _centre;
    std::vector<Node> _nodes;
};

// Winding number of a closed mesh about p (sum of signed solid angles / 4 pi): 1 inside, 0 outside.
// O(F) per point; the independent check of MeshDistance in the tests.
double windingNumber( const TriangleMesh& mesh, const Vec3& p );
} // namespace rubble
