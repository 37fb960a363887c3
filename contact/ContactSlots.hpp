#pragma once
// The per-contact arrays of a contact list (pairs, walls): key, history and whether it touched at the
// last evaluation. (What an evaluation leaves for the gather is the list's own: PairList, WallList.)
#include "ContactGeometry.hpp"
#include "ContactHistory.hpp"

#include "core/DeviceAlgorithms.hpp"

#include <Kokkos_Core.hpp>

#include <cstdint>
#include <string>
#include <type_traits>

namespace rubble
{
// Capacity grows, never shrinks.
template <class MemSpace>
struct ContactSlots
{
    Kokkos::View<ContactKey*, MemSpace> key;
    Kokkos::View<ContactHistory*, MemSpace> hist;
    Kokkos::View<std::uint8_t*, MemSpace> active;
    Index size = 0;

    void resize( Index m )
    {
        if ( key.extent( 0 ) < m )
        {
            const Index cap = grownCapacity( m );
            auto grow = [cap]( auto& v, const char* label ) {
                v = std::decay_t<decltype( v )>(
                    Kokkos::view_alloc( Kokkos::WithoutInitializing, std::string( label ) ), cap );
            };
            grow( key, "rubble::ContactSlots::key" );
            grow( hist, "rubble::ContactSlots::hist" );
            grow( active, "rubble::ContactSlots::active" );
        }
        size = m;
    }
};

} // namespace rubble
