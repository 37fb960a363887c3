#include "ContactHistoryStore.hpp"

#include "Backends.hpp"

#include "core/DeviceAlgorithms.hpp"

#include <Kokkos_UnorderedMap.hpp>

#include <algorithm>
#include <stdexcept>

namespace rubble
{
namespace
{
// New slots take the history of the same key from the carried set, or start from zero.
template <class ExecSpace, class Map, class Slots, class Hist>
void lookupHistory( const ExecSpace& space, const Map& map, const Slots& slots, const Hist& carried, const char* label )
{
    auto keys = slots.key;
    auto hist = slots.hist;
    const Index m = slots.size;
    Kokkos::parallel_for(
        label, Kokkos::RangePolicy<ExecSpace>( space, 0, m ), KOKKOS_LAMBDA( const Index s ) {
            const auto f = map.find( keys( s ) );
            hist( s ) = map.valid_at( f ) ? carried( map.value_at( f ) ) : ContactHistory();
        } );
}

template <class T, class View>
std::vector<T> toHost( const View& v, Index n )
{
    std::vector<T> out( n );
    auto h = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), v );
    for ( Index k = 0; k < n; ++k )
        out[k] = h( k );
    return out;
}

void pushVec3( std::vector<double>& out, const Vec3& a ) { out.insert( out.end(), { a.x, a.y, a.z } ); }
Vec3 readVec3( const std::vector<double>& v, std::size_t k ) { return Vec3( v[3 * k], v[3 * k + 1], v[3 * k + 2] ); }

template <class T>
void pushHistory( T& table, const ContactHistory& h )
{
    pushVec3( table.delta_s, h.delta_s );
    pushVec3( table.delta_t, h.delta_t );
    pushVec3( table.delta_r, h.delta_r );
    pushVec3( table.normal_prev, h.normal_prev );
}
} // namespace

template <class ExecSpace>
void ContactHistoryStore<ExecSpace>::collect( const ExecSpace& space, const ContactSlots<MemSpace>& pairs,
                                              const ContactSlots<MemSpace>& walls )
{
    if ( import_pending )
        return;
    const Index np = pairs.size, nw = walls.size;
    Kokkos::View<Index*, MemSpace> flag( "rubble::ContactSolver::carry_flag", np + nw + 1 );
    auto pa = pairs.active;
    auto wa = walls.active;
    Kokkos::parallel_for(
        "rubble::ContactSolver::carry::flag", Kokkos::RangePolicy<ExecSpace>( space, 0, np + nw ),
        KOKKOS_LAMBDA( const Index s ) { flag( s ) = s < np ? pa( s ) : wa( s - np ); } );
    Kokkos::View<Index*, MemSpace> pos( "rubble::ContactSolver::carry_pos", np + nw + 1 );
    const Index c = exclusiveScan( space, flag, pos, np + nw );
    Kokkos::View<ContactKey*, MemSpace> ck( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::carry_key" ), c );
    Kokkos::View<ContactHistory*, MemSpace> ch( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::carry_hist" ),
                                                c );
    auto pk = pairs.key;
    auto ph = pairs.hist;
    auto wk = walls.key;
    auto wh = walls.hist;
    Kokkos::parallel_for(
        "rubble::ContactSolver::carry::fill", Kokkos::RangePolicy<ExecSpace>( space, 0, np + nw ),
        KOKKOS_LAMBDA( const Index s ) {
            if ( !flag( s ) )
                return;
            ck( pos( s ) ) = s < np ? pk( s ) : wk( s - np );
            ch( pos( s ) ) = s < np ? ph( s ) : wh( s - np );
        } );
    key = ck;
    hist = ch;
}

template <class ExecSpace>
void ContactHistoryStore<ExecSpace>::apply( const ExecSpace& space, ContactSlots<MemSpace>& pairs,
                                            ContactSlots<MemSpace>& walls ) const
{
    const Index c = key.extent( 0 );
    Kokkos::UnorderedMap<ContactKey, Index, MemSpace> map( 2 * c + 16 );
    auto ck = key;
    auto ch = hist;
    Kokkos::parallel_for(
        "rubble::ContactSolver::history::insert", Kokkos::RangePolicy<ExecSpace>( space, 0, c ),
        KOKKOS_LAMBDA( const Index k ) { map.insert( ck( k ), k ); } );
    space.fence();
    if ( map.failed_insert() )
        throw std::runtime_error( "rubble internal error: contact-history map overflow" );
    lookupHistory( space, map, pairs, ch, "rubble::ContactSolver::history::pairs" );
    lookupHistory( space, map, walls, ch, "rubble::ContactSolver::history::walls" );
}

template <class ExecSpace>
void ContactHistoryStore<ExecSpace>::seed( const PairHistoryTable& pairs, const WallHistoryTable& walls )
{
    const Index np = pairs.size(), nw = walls.size();
    Kokkos::View<ContactKey*, Kokkos::HostSpace> hk( "rubble::import_key", np + nw );
    Kokkos::View<ContactHistory*, Kokkos::HostSpace> hh( "rubble::import_hist", np + nw );
    for ( Index k = 0; k < np; ++k )
    {
        hk( k ) = ContactKey{ pairs.id_pair[2 * k], pairs.id_pair[2 * k + 1] };
        hh( k ) = ContactHistory{ readVec3( pairs.delta_s, k ), readVec3( pairs.delta_t, k ),
                                  readVec3( pairs.delta_r, k ), readVec3( pairs.normal_prev, k ) };
    }
    for ( Index k = 0; k < nw; ++k )
    {
        hk( np + k ) = ContactKey{ walls.particle_id[k], kWallKeyTag + walls.wall_index[k] };
        hh( np + k ) = ContactHistory{ readVec3( walls.delta_s, k ), readVec3( walls.delta_t, k ),
                                       readVec3( walls.delta_r, k ), readVec3( walls.normal_prev, k ) };
    }
    key = Kokkos::create_mirror_view_and_copy( MemSpace(), hk );
    hist = Kokkos::create_mirror_view_and_copy( MemSpace(), hh );
    import_pending = true;
}

template <class ExecSpace>
std::vector<Index> ContactHistoryStore<ExecSpace>::touchingOrder( const ContactSlots<MemSpace>& slots, bool wall_order,
                                                                  std::vector<ContactKey>& key_out )
{
    const Index m = slots.size;
    std::vector<Index> order;
    if ( m == 0 )
        return order;
    key_out = toHost<ContactKey>( slots.key, m );
    const auto active = toHost<std::uint8_t>( slots.active, m );
    for ( Index s = 0; s < m; ++s )
        if ( active[s] )
            order.push_back( s );
    std::sort( order.begin(), order.end(),
               [&]( Index x, Index y )
               {
                   const ContactKey &a = key_out[x], &b = key_out[y];
                   if ( wall_order )
                       return a.b != b.b ? a.b < b.b : a.a < b.a;
                   return a.a != b.a ? a.a < b.a : a.b < b.b;
               } );
    return order;
}

namespace
{
// f(key, history) for each touching slot, in canonical order.
template <class Store, class Slots, class F>
void forEachTouching( const Slots& slots, bool wall_order, F&& f )
{
    std::vector<ContactKey> key;
    const auto order = Store::touchingOrder( slots, wall_order, key );
    if ( order.empty() )
        return;
    const auto hist = toHost<ContactHistory>( slots.hist, slots.size );
    for ( Index s : order )
        f( key[s], hist[s] );
}
} // namespace

template <class ExecSpace>
PairHistoryTable ContactHistoryStore<ExecSpace>::pairTable( const ContactSlots<MemSpace>& pairs )
{
    PairHistoryTable t;
    forEachTouching<ContactHistoryStore>( pairs, false,
                                          [&]( const ContactKey& k, const ContactHistory& h )
                                          {
                                              t.id_pair.insert( t.id_pair.end(), { k.a, k.b } );
                                              pushHistory( t, h );
                                          } );
    return t;
}

template <class ExecSpace>
WallHistoryTable ContactHistoryStore<ExecSpace>::wallTable( const ContactSlots<MemSpace>& walls )
{
    WallHistoryTable t;
    forEachTouching<ContactHistoryStore>( walls, true,
                                          [&]( const ContactKey& k, const ContactHistory& h )
                                          {
                                              t.wall_index.push_back( k.b - kWallKeyTag );
                                              t.particle_id.push_back( k.a );
                                              pushHistory( t, h );
                                          } );
    return t;
}

RUBBLE_INSTANTIATE_FOR_BACKENDS( ContactHistoryStore )
} // namespace rubble
