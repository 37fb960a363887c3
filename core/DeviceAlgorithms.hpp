#pragma once
// Small algorithms usable inside kernels.
#include "Types.hpp"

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
} // namespace rubble
