#pragma once
// Which Voronoi tessellation the packing analysis uses (analysis.tessellation; see VoronoiCells.hpp).
// Its own header, free of Kokkos, so that the config readers (and the config fuzzer, which is built
// without Kokkos) can name it.
namespace rubble
{
enum class Tessellation
{
    plain,  // the paper's: each cell the points nearer to its particle's centre
    radical // Laguerre/power cells: nearer in |X - x_i|^2 - r_i^2
};
} // namespace rubble
