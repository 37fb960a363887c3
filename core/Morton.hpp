#pragma once
// 63-bit Morton codes: 21 bits per axis of a position normalised to a bounding cube, interleaved
// as ...z1 y1 x1 z0 y0 x0 (x in the lowest bit of each triple). The octree's keys (tree/), the
// ranks' partition (core/app/run/RankPartition) and the builder's particle order (core/app/pile).
#include "core/Types.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace rubble
{
inline constexpr int kMortonBits = 21; // per axis
inline constexpr std::uint64_t kMortonCells = std::uint64_t( 1 ) << kMortonBits;

// Spreads the lower 21 bits of v so that there are two zero bits between consecutive bits.
KOKKOS_INLINE_FUNCTION std::uint64_t spreadBits3( std::uint64_t v )
{
    v &= 0x1fffffULL;
    v = ( v | ( v << 32 ) ) & 0x1f00000000ffffULL;
    v = ( v | ( v << 16 ) ) & 0x1f0000ff0000ffULL;
    v = ( v | ( v << 8 ) ) & 0x100f00f00f00f00fULL;
    v = ( v | ( v << 4 ) ) & 0x10c30c30c30c30c3ULL;
    v = ( v | ( v << 2 ) ) & 0x1249249249249249ULL;
    return v;
}

KOKKOS_INLINE_FUNCTION std::uint64_t mortonCode( std::uint64_t ix, std::uint64_t iy, std::uint64_t iz )
{
    return spreadBits3( ix ) | ( spreadBits3( iy ) << 1 ) | ( spreadBits3( iz ) << 2 );
}

// Integer cell coordinate (0 .. 2^21-1) of x in [lo, lo + side).
KOKKOS_INLINE_FUNCTION std::uint64_t mortonCoordinate( double x, double lo, double inv_side )
{
    double u = ( x - lo ) * inv_side * double( kMortonCells );
    u = u < 0.0 ? 0.0 : u;
    const double top = double( kMortonCells - 1 );
    return static_cast<std::uint64_t>( u > top ? top : u );
}

// Host: the Morton codes of n points in the cube that bounds them (its side widened by 1e-9 so that
// the farthest point stays inside); coord(i, d) is point i's coordinate d.
template <class Coord>
std::vector<std::uint64_t> mortonCodesInBoundingCube( std::size_t n, const Coord& coord )
{
    double lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
    for ( std::size_t i = 0; i < n; ++i )
        for ( int d = 0; d < 3; ++d )
        {
            lo[d] = std::min( lo[d], coord( i, d ) );
            hi[d] = std::max( hi[d], coord( i, d ) );
        }
    double side = 0;
    for ( int d = 0; d < 3; ++d )
        side = std::max( side, hi[d] - lo[d] );
    const double inv = side > 0 ? 1.0 / ( side * ( 1.0 + 1e-9 ) ) : 1.0;
    std::vector<std::uint64_t> code( n );
    for ( std::size_t i = 0; i < n; ++i )
        code[i] =
            mortonCode( mortonCoordinate( coord( i, 0 ), lo[0], inv ), mortonCoordinate( coord( i, 1 ), lo[1], inv ),
                        mortonCoordinate( coord( i, 2 ), lo[2], inv ) );
    return code;
}

// Inverse of spreadBits3.
KOKKOS_INLINE_FUNCTION std::uint64_t compactBits3( std::uint64_t v )
{
    v &= 0x1249249249249249ULL;
    v = ( v | ( v >> 2 ) ) & 0x10c30c30c30c30c3ULL;
    v = ( v | ( v >> 4 ) ) & 0x100f00f00f00f00fULL;
    v = ( v | ( v >> 8 ) ) & 0x1f0000ff0000ffULL;
    v = ( v | ( v >> 16 ) ) & 0x1f00000000ffffULL;
    v = ( v | ( v >> 32 ) ) & 0x1fffffULL;
    return v;
}
} // namespace rubble
