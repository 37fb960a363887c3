#pragma once
// The hashed cell list of contact detection (SPEC "Contact"): cells of 2 r_min + skin over all
// particles (owned and ghosts), hashed so that any extent (shed particles far away) costs O(N)
// memory; built count -> scan -> fill, each bucket then sorted so that everything after it is
// deterministic whatever the atomic fill order. A polydisperse set also gets coarser levels of
// cells (edges x 2, x 4, x 8, up to 2 r_max + skin): a boulder searches a cube of half-width
// 2 r_i + skin in the coarsest level whose cells are no larger than that, not in thousands of
// cells of the finest (the pairs found are the same; NeighbourList.cpp).
#include "core/ParticleState.hpp"

#include <cstddef>
#include <cstdint>

namespace rubble
{
// Hashed cell coordinates.
struct CellHash
{
    double inv_cell;
    std::uint64_t mask;
    KOKKOS_INLINE_FUNCTION std::int64_t coord( double x ) const
    {
        return static_cast<std::int64_t>( Kokkos::Experimental::floor( x * inv_cell ) );
    }
    KOKKOS_INLINE_FUNCTION std::uint64_t bucket( std::int64_t cx, std::int64_t cy, std::int64_t cz ) const
    {
        std::uint64_t h = static_cast<std::uint64_t>( cx ) * 0x9E3779B97F4A7C15ULL;
        h ^= static_cast<std::uint64_t>( cy ) * 0xC2B2AE3D27D4EB4FULL;
        h ^= static_cast<std::uint64_t>( cz ) * 0x165667B19E3779F9ULL;
        h ^= h >> 29;
        return h & mask;
    }
    template <class X>
    KOKKOS_INLINE_FUNCTION std::uint64_t bucketOf( const X& x, Index i ) const
    {
        return bucket( coord( x( i, 0 ) ), coord( x( i, 1 ) ), coord( x( i, 2 ) ) );
    }
};

constexpr int kCellLevels = 4; // the most levels of a cell list (edges x 1, 2, 4, 8)

template <class ExecSpace>
struct CellList
{
    using MemSpace = typename ExecSpace::memory_space;
    using IndexView = Kokkos::View<Index*, MemSpace>;

    // Level l's bucket b holds particles[l](offset[l](b) .. offset[l](b + 1) - 1), ascending.
    IndexView offset[kCellLevels], particles[kCellLevels];
    std::size_t buckets = 0;
    int levels = 1;
    double r_min = 0.0; // smallest radius, m
    double skin = 0.0;  // search margin, m (skin_m, or 0.2 r_min when skin_m is 0)
    double cell = 0.0;  // cell edge of level 0, 2 r_min + skin, m (level l: cell 2^l)

    double edge( int level ) const { return cell * double( 1 << level ); }
    CellHash hash( int level = 0 ) const { return CellHash{ 1.0 / edge( level ), buckets - 1 }; }

    // Rebuilds over p's owned and ghost particles; throws std::runtime_error for a radius <= 0.
    void build( const ExecSpace& space, const ParticleState<MemSpace>& p, double skin_m );
    // Frees the buckets (only a list build reads them; r_min, skin and cell stay).
    void release()
    {
        for ( int l = 0; l < kCellLevels; ++l )
        {
            offset[l] = IndexView();
            particles[l] = IndexView();
        }
    }
};
} // namespace rubble
