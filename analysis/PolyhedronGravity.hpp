#pragma once
// Exact gravity of a constant-density polyhedron (Werner & Scheeres 1997, Celest. Mech. 65, 313):
//
//   U(p)   =  G rho / 2 [ sum_e  r_e . E_e . r_e L_e  -  sum_f  r_f . F_f . r_f w_f ]     (their Eq. 15)
//   g(p)   = -G rho     [ sum_e  E_e . r_e L_e        -  sum_f  F_f . r_f w_f ]           (Eq. 16)
//   lap U  = -G rho sum_f w_f  (= -4 pi G rho inside, 0 outside)                          (Eq. 17)
//
// r_e, r_f: vectors from the field point p to any point of edge e / facet f; F_f = n_f n_f^T;
// E_e = n_A n_A,e^T + n_B n_B,e^T with n_X,e the outward normal of edge e in the plane of facet X;
// L_e = ln((a + b + e)/(a + b - e)) (a, b: distances to the edge's ends, e: its length); w_f the
// signed solid angle of facet f seen from p. Valid inside, outside and on the surface (off edges).
// U is positive (U = G int rho/|r| dV) and g = grad U points into the body.
#include "ShapeModel.hpp"

#include <vector>

namespace rubble
{
class PolyhedronGravity
{
  public:
    PolyhedronGravity( const TriangleMesh& mesh, double density_kg_m3 );

    struct Field
    {
        Vec3 acceleration;    // m/s^2
        double potential = 0; // U, J/kg (positive)
        double laplacian = 0; // 1/s^2; -4 pi G rho inside
    };
    Field at( const Vec3& p ) const;

  private:
    struct Edge
    {
        int a, b;       // vertex indices
        double E[3][3]; // dyad E_e
    };
    std::vector<Vec3> _v;
    std::vector<std::array<int, 3>> _f;
    std::vector<Vec3> _n;
    std::vector<Edge> _edges;
    double _g_rho;
};
} // namespace rubble
