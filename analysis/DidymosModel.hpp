#pragma once
// The embedded default shape: a Didymos-like body generated in code, so that `rubble build` and the
// demo need no data file. It is a spinning top — a superellipsoid of revolution
//
//     ((x/a)^2 + (y/b)^2)^(n/2) + |z/c|^n = 1,   a, b, c = 416, 419, 393 m,
//
// whose exponent n (~1.6, between an ellipsoid n = 2 and a bicone n = 1) is solved so that the
// volume is the radar model's 0.24855 km^3 (D_eq = 780 m) with its extents 832 x 838 x 786 m
// (Naidu et al. 2020). The volume of the solid is 2 pi a b c G(1+1/n) G(1+2/n) / G(1+3/n); the mesh
// is scaled by a factor of 1 + O(1e-4) so that the polyhedron's own volume is exact. Whenever a
// shape file is given, the real radar model is used instead.
#include "ShapeModel.hpp"

namespace rubble
{
struct DidymosLikeParams
{
    double a = 416.0, b = 419.0, c = 393.0; // semi-axes, m
    double volume = 0.24855e9;              // m^3
    int n_lon = 96, n_lat = 48;             // mesh resolution
};

// The exponent n that gives the volume for the semi-axes (bisection on the closed form).
double didymosLikeExponent( const DidymosLikeParams& p );

// Closed, outward-wound, centred and aligned (largest moment along z) mesh.
TriangleMesh makeDidymosLike( const DidymosLikeParams& p = DidymosLikeParams() );

// The mesh of ((x/a)^2 + (y/b)^2)^(n/2) + |z/c|^n = 1 (n = 2: an ellipsoid; a = b = c: a sphere),
// vertices on the surface (inscribed), n_lon x (n_lat - 1) rings plus two poles.
TriangleMesh makeSuperellipsoidMesh( double a, double b, double c, double n, int n_lon, int n_lat );
} // namespace rubble
