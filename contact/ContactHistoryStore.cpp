#include "ContactHistoryStore.hpp"

#include "Backends.hpp"

#include "core/DeviceAlgorithms.hpp"

#include <Kokkos_UnorderedMap.hpp>

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace rubble
{
namespace
{
// New slots take the history of the same key from the carried set, or start from zero.
template <class ExecSpace, class Map, class Slots, class Keys, class Hist>
void lookupHistory( const ExecSpace& space, const Map& map, const Slots& slots, const Keys& keys, const Hist& carried,
                    const char* label )
{
    auto hist = slots.hist;
    const Index m = slots.size;
    Kokkos::parallel_for(
        label, Kokkos::RangePolicy<ExecSpace>( space, 0, m ), KOKKOS_LAMBDA( const Index s ) {
            const auto f = map.find( keys( s ) );
            hist( s ) = map.valid_at( f ) ? carried( map.value_at( f ) ) : ContactHistory();
        } );
}

void pushVec3( std::vector<double>& out, const Vec3& a ) { out.insert( out.end(), { a.x, a.y, a.z } ); }
Vec3 readVec3( const std::vector<double>& v, std::size_t k ) { return Vec3( v[3 * k], v[3 * k + 1], v[3 * k + 2] ); }

template <class T>
void pushHistory( T& table, const ContactHistory& h )
{
    pushVec3( table.delta_s, h.delta_s );
    pushVec3( table.delta_r, h.delta_r );
    pushVec3( table.normal_prev, h.normal_prev );
    table.twist.push_back( h.delta_t );
}

// Row k of a history table (a file without the twist column gets it from its delta_t in readSnapshot).
template <class T>
ContactHistory readHistory( const T& table, std::size_t k )
{
    ContactHistory h;
    h.delta_s = readVec3( table.delta_s, k );
    h.delta_r = readVec3( table.delta_r, k );
    h.normal_prev = readVec3( table.normal_prev, k );
    h.delta_t = table.twist[k];
    return h;
}
} // namespace

template <class ExecSpace>
void ContactHistoryStore<ExecSpace>::collect( const ExecSpace& space, const ContactSlots<MemSpace>& pairs,
                                              const PairKeys<MemSpace>& pk, const ContactSlots<MemSpace>& walls,
                                              const WallKeys<MemSpace>& wk )
{
    if ( import_pending )
        return;
    const Index np = pairs.size, nw = walls.size;
    auto pa = pairs.active;
    auto wa = walls.active;
    // Count, then copy in slot order with a scan (no per-slot scratch arrays: the carry is the
    // rebuild's memory peak, docs/performance.md "Memory").
    Index c = 0;
    Kokkos::parallel_reduce(
        "rubble::ContactSolver::carry::count", Kokkos::RangePolicy<ExecSpace>( space, 0, np + nw ),
        KOKKOS_LAMBDA( const Index s, Index& sum ) { sum += ( s < np ? pa( s ) : wa( s - np ) ) != 0 ? 1 : 0; }, c );
    Kokkos::View<ContactKey*, MemSpace> ck( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::carry_key" ), c );
    Kokkos::View<ContactHistory*, MemSpace> ch( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::carry_hist" ),
                                                c );
    auto ph = pairs.hist;
    auto wh = walls.hist;
    Kokkos::parallel_scan(
        "rubble::ContactSolver::carry::fill", Kokkos::RangePolicy<ExecSpace>( space, 0, np + nw ),
        KOKKOS_LAMBDA( const Index s, Index& pos, const bool final ) {
            if ( ( s < np ? pa( s ) : wa( s - np ) ) == 0 )
                return;
            if ( final )
            {
                ck( pos ) = s < np ? pk( s ) : wk( s - np );
                ch( pos ) = s < np ? ph( s ) : wh( s - np );
            }
            ++pos;
        } );
    key = ck;
    hist = ch;
}

template <class ExecSpace>
void ContactHistoryStore<ExecSpace>::apply( const ExecSpace& space, ContactSlots<MemSpace>& pairs,
                                            const PairKeys<MemSpace>& pair_keys, ContactSlots<MemSpace>& walls,
                                            const WallKeys<MemSpace>& wall_keys ) const
{
    const Index c = key.extent( 0 );
    if ( c > Index( std::numeric_limits<std::uint32_t>::max() ) )
        throw std::runtime_error(
            "rubble: " + std::to_string( c ) +
            " touching contacts on one rank to carry over; at most 2^32 - 1 (run on more MPI ranks)" );
    // A chained hash map (Kokkos::UnorderedMap): a load factor of 0.8 costs little and 28 bytes
    // per entry (key, 32-bit value, chain links) instead of 2 x that at half load.
    Kokkos::UnorderedMap<ContactKey, std::uint32_t, MemSpace> map( c + c / 4 + 64 );
    auto ck = key;
    auto ch = hist;
    Kokkos::parallel_for(
        "rubble::ContactSolver::history::insert", Kokkos::RangePolicy<ExecSpace>( space, 0, c ),
        KOKKOS_LAMBDA( const Index k ) { map.insert( ck( k ), static_cast<std::uint32_t>( k ) ); } );
    space.fence();
    if ( map.failed_insert() )
        throw std::runtime_error( "rubble internal error: contact-history map overflow" );
    lookupHistory( space, map, pairs, pair_keys, ch, "rubble::ContactSolver::history::pairs" );
    lookupHistory( space, map, walls, wall_keys, ch, "rubble::ContactSolver::history::walls" );
}

template <class ExecSpace>
void ContactHistoryStore<ExecSpace>::seed( const PairHistoryTable& pairs, const WallHistoryTable& walls )
{
    const Index np = pairs.size(), nw = walls.size();
    if ( !pairs.columnsAgree() || !walls.columnsAgree() )
        throw std::invalid_argument( "rubble internal error: a contact-history table's columns differ in length "
                                     "(delta_s, delta_r, normal_prev: 3 per contact; twist: 1)" );
    Kokkos::View<ContactKey*, Kokkos::HostSpace> hk( "rubble::import_key", np + nw );
    Kokkos::View<ContactHistory*, Kokkos::HostSpace> hh( "rubble::import_hist", np + nw );
    for ( Index k = 0; k < np; ++k )
    {
        hk( k ) = ContactKey{ pairs.id_pair[2 * k], pairs.id_pair[2 * k + 1] };
        hh( k ) = readHistory( pairs, k );
    }
    for ( Index k = 0; k < nw; ++k )
    {
        hk( np + k ) = ContactKey{ walls.particle_id[k], kWallKeyTag + walls.wall_index[k] };
        hh( np + k ) = readHistory( walls, k );
    }
    key = Kokkos::create_mirror_view_and_copy( MemSpace(), hk );
    hist = Kokkos::create_mirror_view_and_copy( MemSpace(), hh );
    import_pending = true;
}

namespace
{
// The table's columns sized for n contacts (no reallocation while it fills).
template <class T>
void reserveHistory( T& table, std::size_t n )
{
    for ( auto* v : { &table.delta_s, &table.delta_r, &table.normal_prev } )
        v->reserve( 3 * n );
    table.twist.reserve( n );
}

// f(key, history) for each touching slot, in canonical order; reserve(count) first.
template <class Store, class Slots, class Keys, class R, class F>
void forEachTouching( const Slots& slots, const Keys& device_keys, bool wall_order, R&& reserve, F&& f )
{
    const auto keys = onHost( device_keys );
    const auto order = Store::touchingOrder( slots, keys, wall_order );
    if ( order.empty() )
        return;
    reserve( order.size() );
    const auto hist = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), slots.hist );
    for ( Index s : order )
        f( keys( s ), hist( s ) );
}
} // namespace

template <class ExecSpace>
PairHistoryTable ContactHistoryStore<ExecSpace>::pairTable( const ContactSlots<MemSpace>& pairs,
                                                            const PairKeys<MemSpace>& keys )
{
    PairHistoryTable t;
    forEachTouching<ContactHistoryStore>(
        pairs, keys, false,
        [&]( std::size_t n )
        {
            t.id_pair.reserve( 2 * n );
            reserveHistory( t, n );
        },
        [&]( const ContactKey& k, const ContactHistory& h )
        {
            t.id_pair.insert( t.id_pair.end(), { k.a, k.b } );
            pushHistory( t, h );
        } );
    return t;
}

template <class ExecSpace>
WallHistoryTable ContactHistoryStore<ExecSpace>::wallTable( const ContactSlots<MemSpace>& walls,
                                                            const WallKeys<MemSpace>& keys )
{
    WallHistoryTable t;
    forEachTouching<ContactHistoryStore>(
        walls, keys, true,
        [&]( std::size_t n )
        {
            t.wall_index.reserve( n );
            t.particle_id.reserve( n );
            reserveHistory( t, n );
        },
        [&]( const ContactKey& k, const ContactHistory& h )
        {
            t.wall_index.push_back( k.b - kWallKeyTag );
            t.particle_id.push_back( k.a );
            pushHistory( t, h );
        } );
    return t;
}

template <class ExecSpace>
PairHistoryBlocks ContactHistoryStore<ExecSpace>::pairBlocks( const ContactSlots<MemSpace>& pairs,
                                                              const PairKeys<MemSpace>& device_keys )
{
    struct Source
    {
        HostPairKeys<MemSpace> keys;
        typename Kokkos::View<ContactHistory*, MemSpace>::HostMirror hist;
        std::vector<Index> order;
    };
    auto src = std::make_shared<Source>();
    src->keys = onHost( device_keys );
    src->order = touchingOrder( pairs, src->keys, false );
    src->hist = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), pairs.hist );
    PairHistoryBlocks b;
    b.rows = src->order.size();
    b.fill = [src]( std::size_t first, std::size_t count, PairHistoryTable& t )
    {
        t.id_pair.reserve( 2 * count );
        reserveHistory( t, count );
        for ( std::size_t k = first; k < first + count; ++k )
        {
            const Index s = src->order[k];
            const ContactKey key = src->keys( s );
            t.id_pair.insert( t.id_pair.end(), { key.a, key.b } );
            pushHistory( t, src->hist( s ) );
        }
    };
    return b;
}

RUBBLE_INSTANTIATE_FOR_BACKENDS( ContactHistoryStore )
} // namespace rubble
