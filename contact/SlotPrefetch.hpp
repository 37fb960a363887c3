#pragma once
// Software prefetch of a long pair list's per-slot data ahead of the host contact kernels
// (ContactForces.hpp): the slots' histories ahead of the lanes (evaluatePairSlotsInLanes) and the
// partner shares ahead of the gather (gatherContactForces). An owner's slots lie after the last
// owner's, so the histories are read as one forward stream, but with gaps (the apart slots' are not
// read) that the hardware prefetcher does not run ahead of: on the 100,000-sphere bed (37 MB of
// histories) the first load of each touching slot's history was the kernel's largest stall.
// Streaming every cache line a fixed distance ahead took 8-11% off the step there; where the
// histories fit in the last-level cache (the 20,000-sphere bed, 7 MB) it cost 2-3% (the prefetches'
// own instructions), hence the size threshold. The gather reads each particle's partner shares
// through the reverse index, scattered over the slots; asking for those of the particle 16 ahead
// took 3-4% more off the 100k bed with the gather (1 thread). docs/performance.md, "History
// prefetch". Prefetching changes no arithmetic: the same bits.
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

// Whether a list of this many pair slots prefetches (its histories, its partner shares).
inline bool prefetchesSlotData( std::size_t slots )
{
    return slots * sizeof( ContactHistory ) > kPrefetchHistoriesAboveBytes;
}

// The gather asks for the partner shares of the particle this many ahead (4 and 16 measured alike).
inline constexpr int kPrefetchSharesAhead = 16;

// Asks for the cache line at this address (a hint: it never faults, whatever the address). Host
// code; a no-op in device code.
KOKKOS_FORCEINLINE_FUNCTION void prefetchLine( std::uintptr_t address )
{
#if defined( __GNUC__ ) && !defined( __CUDA_ARCH__ ) && !defined( __HIP_DEVICE_COMPILE__ )
    __builtin_prefetch( reinterpret_cast<const void*>( address ) );
#else
    (void)address;
#endif
}

// A forward stream of prefetches: upTo(h) asks for every cache line up to kPrefetchAheadBytes past
// h that it has not asked for yet (one instruction per 64 bytes of history).
struct HistoryPrefetch
{
    std::uintptr_t next = 0; // (addresses as integers: the stream runs past the array's end, where a
                             // prefetch is harmless, but a pointer would be undefined)

    KOKKOS_FORCEINLINE_FUNCTION void upTo( const ContactHistory* h )
    {
        const std::uintptr_t at = reinterpret_cast<std::uintptr_t>( h ), to = at + kPrefetchAheadBytes;
        next = next < at ? at : next;
        for ( ; next < to; next += 64 )
            prefetchLine( next );
    }
};
} // namespace rubble
