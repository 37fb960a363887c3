#pragma once
// Software prefetch of the pair slots' histories ahead of the host evaluation (ContactForces.hpp,
// evaluatePairSlotsInLanes). An owner's slots lie after the last owner's, so the histories are read
// as one forward stream, but with gaps (the apart slots' are not read) that the hardware prefetcher
// does not run ahead of: on the 100,000-sphere bed (37 MB of histories) the first load of each touching
// slot's history was the kernel's largest stall. Streaming every cache line a fixed distance ahead
// took 8-11% off the step there; where the histories fit in the last-level cache (the 20,000-sphere
// bed, 7 MB) it cost 2-3% (the prefetches' own instructions), hence the size threshold
// (docs/performance.md, "History prefetch"). Prefetching changes no arithmetic: the same bits.
#include "ContactHistory.hpp"

#include <cstddef>
#include <cstdint>

namespace rubble
{
// Prefetch only where the histories exceed this: on the beds, 7 MB (20k) +2-3% slower, 11 MB (30k)
// the same to 1-3% slower, 18.5 MB (50k) 4-14% faster, 37 MB (100k) 8-11% faster.
inline constexpr std::size_t kPrefetchHistoriesAboveBytes = std::size_t( 16 ) << 20;
// How far ahead of the slot being read (32 histories; 1, 2.5 and 5 KB measured the same at 100k).
inline constexpr std::uintptr_t kPrefetchAheadBytes = 2560;

// Whether a list of this many pair slots streams its histories.
inline bool prefetchesHistories( std::size_t slots )
{
    return slots * sizeof( ContactHistory ) > kPrefetchHistoriesAboveBytes;
}

// A forward stream of prefetches: upTo(h) asks for every cache line up to kPrefetchAheadBytes past
// h that it has not asked for yet (one instruction per 64 bytes of history). Host code; a no-op in
// device code.
struct HistoryPrefetch
{
    std::uintptr_t next = 0; // (addresses as integers: the stream runs past the array's end, where a
                             // prefetch is harmless, it never faults, but a pointer would be undefined)

    KOKKOS_FORCEINLINE_FUNCTION void upTo( const ContactHistory* h )
    {
#if defined( __GNUC__ ) && !defined( __CUDA_ARCH__ ) && !defined( __HIP_DEVICE_COMPILE__ )
        const std::uintptr_t at = reinterpret_cast<std::uintptr_t>( h ), to = at + kPrefetchAheadBytes;
        next = next < at ? at : next;
        for ( ; next < to; next += 64 )
            __builtin_prefetch( reinterpret_cast<const void*>( next ) );
#else
        (void)h;
#endif
    }
};
} // namespace rubble
