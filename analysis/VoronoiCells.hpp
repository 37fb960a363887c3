#pragma once
// Voronoi cells of the particles with the shape model as the outer boundary (Voro++; paper Sec.
// 3.2, Eqs. 13-14), and each particle's depth below the surface.
//
// Positions are in the body frame (the frame of the shape). A cell is cut by the tangent plane of
// the shape at the point of the surface nearest to its particle (the boundary seen locally); a
// particle whose centre is outside the shape gets no cell (volume 0). Internal cells, far from the
// surface, are bounded by their neighbours only, so eta_B (internal particles only) does not
// depend on this choice. Without a shape, the boundary is the sphere that holds all particles.
// Cells are computed on all host threads, each with its own container over all particles.
//
// Two tessellations: `plain` (the paper's: each cell the points nearer to its particle's centre)
// and `radical` (Laguerre/power cells: nearer in power distance |X - x_i|^2 - r_i^2, so the
// boundary between two touching spheres is their common tangent plane). For equal radii they are
// the same cells. In a mixture a plain cell can be smaller than its own sphere (the bisector of a
// boulder and a small neighbour cuts through the boulder: eta_i up to ~4.6 in the PPC pile), a
// radical cell holds its sphere (eta_i <= 1 up to the contacts' overlaps).
#include "ShapeModel.hpp"
#include "Tessellation.hpp"

#include <vector>

namespace rubble
{
struct VoronoiResult
{
    std::vector<double> volume; // m^3 per particle; 0 = no cell
    std::vector<double> depth;  // m below the boundary (positive inside)
    double seconds = 0;         // wall time of the tessellation
};

VoronoiResult voronoiCells( const std::vector<Vec3>& x, const std::vector<double>& radius, const TriangleMesh* shape,
                            Tessellation kind = Tessellation::plain );

// eta_i = 4/3 pi r_i^3 / V_i (Eq. 13), the local packing fraction of one cell (0 without a cell).
double localPackingFraction( double radius, double cell_volume );

// eta_B (Eq. 14): mean of eta_i = 4/3 pi r_i^3 / V_i (Eq. 13) over the particles with a cell deeper
// than min_depth (and selected, when `selected` is not empty); also returns their count.
double internalPackingFraction( const VoronoiResult& v, const std::vector<double>& radius, double min_depth,
                                std::size_t& count, const std::vector<std::uint8_t>& selected = {} );
} // namespace rubble
