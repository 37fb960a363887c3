#pragma once
// Small algorithms usable inside kernels, and the device-wide building blocks of CSR lists.
#include "Types.hpp"

#include <string>

namespace rubble
{
// Sorts v(begin..end-1) in place by less(a, b) (stable insertion sort: for the short segments of
// cell buckets, neighbour lists and sort ties, where it makes atomic fill orders deterministic).
template <class View, class Less>
KOKKOS_INLINE_FUNCTION void insertionSort( const View& v, Index begin, Index end, const Less& less )
{
    for ( Index a = begin + 1; a < end; ++a )
    {
        const auto x = v( a );
        Index b = a;
        for ( ; b > begin && less( x, v( b - 1 ) ); --b )
            v( b ) = v( b - 1 );
        v( b ) = x;
    }
}

// Exclusive scan of counts(0..n-1) into offsets(0..n) (offsets(n) = the total); returns the total.
template <class ExecSpace, class View>
Index exclusiveScan( const ExecSpace& space, const View& counts, const View& offsets, Index n )
{
    Index total = 0;
    Kokkos::parallel_scan(
        "rubble::exclusiveScan", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index i, Index& sum, const bool final ) {
            const Index c = counts( i );
            if ( final )
                offsets( i ) = sum;
            sum += c;
            if ( final && i + 1 == n )
                offsets( n ) = sum;
        },
        total );
    if ( n == 0 )
        Kokkos::deep_copy( space, Kokkos::subview( offsets, 0 ), Index( 0 ) );
    return total;
}

// The capacity an array grows to when it must hold n entries: 1/16 of headroom, so that a list
// whose size drifts up by a few percent between rebuilds is not reallocated each time, without
// the 50% a doubling-style policy would hold in reserve (docs/performance.md, "Memory").
inline std::size_t grownCapacity( std::size_t n ) { return n + n / 16 + 64; }

// Grows v to hold at least n entries (uninitialised, with headroom); never shrinks. The old
// contents are not kept, so they are freed before the new array is allocated (no moment with both).
template <class View>
void ensureSize( View& v, std::size_t n, const char* label )
{
    if ( v.extent( 0 ) < n )
    {
        v = View();
        v = View( Kokkos::view_alloc( Kokkos::WithoutInitializing, std::string( label ) ), grownCapacity( n ) );
    }
}
} // namespace rubble
