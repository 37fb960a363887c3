#include "ContactSolver.hpp"

#include "core/DeviceAlgorithms.hpp"

#include <Kokkos_UnorderedMap.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace rubble
{
namespace
{
// Hashed cell coordinates: any extent (shed particles far away) with memory O(N).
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

// Visits the candidate partners j of owner i: r_j <= r_i (ties: larger id), |x_j - x_i| < r_i + r_j + skin.
template <class MemSpace>
struct PairSearch
{
    Kokkos::View<double* [3], MemSpace> x;
    Kokkos::View<double*, MemSpace> r;
    Kokkos::View<ParticleId*, MemSpace> id;
    Kokkos::View<Index*, MemSpace> bucket_offset, bucket_particles;
    CellHash hash;
    double skin;

    KOKKOS_INLINE_FUNCTION bool owns( Index i, Index j ) const
    {
        return r( j ) < r( i ) || ( r( j ) == r( i ) && id( j ) > id( i ) );
    }

    template <class F>
    KOKKOS_INLINE_FUNCTION void forEach( Index i, F&& f ) const
    {
        const Vec3 xi = load3( x, i );
        const double ri = r( i );
        const double reach = 2.0 * ri + skin;
        std::int64_t lo[3], hi[3];
        for ( int d = 0; d < 3; ++d )
        {
            lo[d] = hash.coord( xi[d] - reach );
            hi[d] = hash.coord( xi[d] + reach );
        }
        for ( std::int64_t cx = lo[0]; cx <= hi[0]; ++cx )
            for ( std::int64_t cy = lo[1]; cy <= hi[1]; ++cy )
                for ( std::int64_t cz = lo[2]; cz <= hi[2]; ++cz )
                {
                    const std::uint64_t b = hash.bucket( cx, cy, cz );
                    for ( Index k = bucket_offset( b ); k < bucket_offset( b + 1 ); ++k )
                    {
                        const Index j = bucket_particles( k );
                        if ( j == i || !owns( i, j ) )
                            continue;
                        // The bucket may hold other cells (hash collisions): visit j from its own cell only.
                        if ( hash.coord( x( j, 0 ) ) != cx || hash.coord( x( j, 1 ) ) != cy ||
                             hash.coord( x( j, 2 ) ) != cz )
                            continue;
                        const double cut = ri + r( j ) + skin;
                        if ( norm2( load3( x, j ) - xi ) < cut * cut )
                            f( j );
                    }
                }
    }
};

// Exclusive scan of counts(0..n-1) into offsets(0..n); returns the total.
template <class ExecSpace, class View>
Index exclusiveScan( const ExecSpace& space, const View& counts, const View& offsets, Index n )
{
    Index total = 0;
    Kokkos::parallel_scan(
        "rubble::ContactSolver::scan", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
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

template <class View>
void ensureSize( View& v, std::size_t n, const char* label )
{
    if ( v.extent( 0 ) < n )
        v = View( Kokkos::view_alloc( Kokkos::WithoutInitializing, std::string( label ) ), n + n / 2 + 16 );
}
} // namespace

template <class ExecSpace>
ContactSolver<ExecSpace>::ContactSolver( const ContactParams& params )
    : _params( params ), _walls( "rubble::ContactSolver::walls", params.walls.size() )
{
    auto h = Kokkos::create_mirror_view( _walls );
    for ( std::size_t w = 0; w < params.walls.size(); ++w )
        h( w ) = params.walls[w];
    Kokkos::deep_copy( _walls, h );
    _own_offset = IndexView( "rubble::ContactSolver::own_offset", 1 );
    _rev_offset = IndexView( "rubble::ContactSolver::rev_offset", 1 );
    _wall_offset = IndexView( "rubble::ContactSolver::wall_offset", 1 );
}

template <class ExecSpace>
bool ContactSolver<ExecSpace>::needsRebuild( const ExecSpace& space, const ParticleState<MemSpace>& p, double t )
{
    if ( !_valid || p.numOwned() != _n_built || p.size() != _n_all_built )
        return true;
    auto x = p.x;
    auto x0 = _x_built;
    double max_d2 = 0.0;
    Kokkos::parallel_reduce(
        "rubble::ContactSolver::displacement", Kokkos::RangePolicy<ExecSpace>( space, 0, p.size() ),
        KOKKOS_LAMBDA( const Index i, double& m ) {
            const double d2 = norm2( load3( x, i ) - load3( x0, i ) );
            if ( d2 > m )
                m = d2;
        },
        Kokkos::Max<double>( max_d2 ) );
    double wall_d = 0.0;
    for ( const auto& w : _params.walls )
        wall_d = std::max( wall_d, norm( w.offset( t ) - w.offset( _t_built ) ) );
    const double d = std::sqrt( max_d2 );
    // Two particles approach by at most 2d, a particle and a wall by d + wall_d.
    return 2.0 * d >= _skin || d + wall_d >= _skin;
}

template <class ExecSpace>
void ContactSolver<ExecSpace>::buildCellList( const ExecSpace& space, const ParticleState<MemSpace>& p )
{
    const Index n_all = p.size();
    auto r = p.radius;
    double r_min = 0, r_max = 0;
    Kokkos::parallel_reduce(
        "rubble::ContactSolver::radii", Kokkos::RangePolicy<ExecSpace>( space, 0, n_all ),
        KOKKOS_LAMBDA( const Index i, double& lo, double& hi ) {
            if ( r( i ) < lo )
                lo = r( i );
            if ( r( i ) > hi )
                hi = r( i );
        },
        Kokkos::Min<double>( r_min ), Kokkos::Max<double>( r_max ) );
    if ( n_all == 0 )
        r_min = r_max = 1.0;
    if ( !( r_min > 0.0 ) )
        throw std::runtime_error( "rubble: contact detection needs positive radii (smallest radius " +
                                  std::to_string( r_min ) + " m)" );
    _stats.r_min = r_min;
    _skin = _params.skin > 0 ? _params.skin : 0.2 * r_min;
    _cell = 2.0 * r_min + _skin;
    std::size_t nb = 16;
    while ( nb < 2 * n_all )
        nb *= 2;
    _n_buckets = nb;
    const CellHash hash{ 1.0 / _cell, nb - 1 };

    IndexView count( "rubble::ContactSolver::bucket_count", nb );
    ensureSize( _bucket_offset, nb + 1, "rubble::ContactSolver::bucket_offset" );
    ensureSize( _bucket_particles, n_all, "rubble::ContactSolver::bucket_particles" );
    auto x = p.x;
    auto offset = _bucket_offset;
    auto particles = _bucket_particles;
    Kokkos::parallel_for(
        "rubble::ContactSolver::cells::count", Kokkos::RangePolicy<ExecSpace>( space, 0, n_all ),
        KOKKOS_LAMBDA( const Index i ) { Kokkos::atomic_increment( &count( hash.bucketOf( x, i ) ) ); } );
    exclusiveScan( space, count, offset, nb );
    Kokkos::deep_copy( space, count, Index( 0 ) );
    Kokkos::parallel_for(
        "rubble::ContactSolver::cells::fill", Kokkos::RangePolicy<ExecSpace>( space, 0, n_all ),
        KOKKOS_LAMBDA( const Index i ) {
            const auto b = hash.bucketOf( x, i );
            particles( offset( b ) + Kokkos::atomic_fetch_add( &count( b ), Index( 1 ) ) ) = i;
        } );
    // Atomic fill order varies between runs: sort each bucket so that everything after is deterministic.
    Kokkos::parallel_for(
        "rubble::ContactSolver::cells::sort", Kokkos::RangePolicy<ExecSpace>( space, 0, nb ),
        KOKKOS_LAMBDA( const Index b ) {
            insertionSort( particles, offset( b ), offset( b + 1 ), []( Index u, Index w ) { return u < w; } );
        } );
}

template <class ExecSpace>
void ContactSolver<ExecSpace>::buildPairs( const ExecSpace& space, const ParticleState<MemSpace>& p )
{
    const Index n = p.numOwned();
    const PairSearch<MemSpace> search{
        p.x, p.radius, p.id, _bucket_offset, _bucket_particles, CellHash{ 1.0 / _cell, _n_buckets - 1 }, _skin };
    // count -> scan -> fill
    IndexView count( "rubble::ContactSolver::pair_count", n + 1 );
    Kokkos::parallel_for(
        "rubble::ContactSolver::pairs::count", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index i ) {
            Index c = 0;
            search.forEach( i, [&]( Index ) { ++c; } );
            count( i ) = c;
        } );
    ensureSize( _own_offset, n + 1, "rubble::ContactSolver::own_offset" );
    const Index m = exclusiveScan( space, count, _own_offset, n );
    ensureSize( _slot_i, m, "rubble::ContactSolver::slot_i" );
    ensureSize( _slot_j, m, "rubble::ContactSolver::slot_j" );
    _pairs.resize( m );
    auto own = _own_offset;
    auto si = _slot_i;
    auto sj = _slot_j;
    auto key = _pairs.key;
    auto id = p.id;
    Kokkos::parallel_for(
        "rubble::ContactSolver::pairs::fill", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index i ) {
            Index s = own( i );
            search.forEach( i,
                            [&]( Index j )
                            {
                                si( s ) = i;
                                sj( s ) = j;
                                ++s;
                            } );
            // Canonical order (by partner id): the force sums below then do not depend on when
            // or from which positions the list was built (restart = no restart, bitwise).
            insertionSort( sj, own( i ), own( i + 1 ), [&]( Index u, Index w ) { return id( u ) < id( w ); } );
            for ( Index a = own( i ); a < own( i + 1 ); ++a )
                key( a ) = ContactKey{ id( i ), id( sj( a ) ) };
        } );
    _stats.candidate_pairs = m;

    // Reverse CSR: for each owned partner j, the slots where it is j (sorted by owner id).
    Kokkos::deep_copy( space, count, Index( 0 ) );
    Kokkos::parallel_for(
        "rubble::ContactSolver::reverse::count", Kokkos::RangePolicy<ExecSpace>( space, 0, m ),
        KOKKOS_LAMBDA( const Index s ) {
            if ( sj( s ) < n )
                Kokkos::atomic_increment( &count( sj( s ) ) );
        } );
    ensureSize( _rev_offset, n + 1, "rubble::ContactSolver::rev_offset" );
    const Index m_rev = exclusiveScan( space, count, _rev_offset, n );
    ensureSize( _rev_slots, m_rev, "rubble::ContactSolver::rev_slots" );
    auto rev = _rev_offset;
    auto rslots = _rev_slots;
    Kokkos::deep_copy( space, count, Index( 0 ) );
    Kokkos::parallel_for(
        "rubble::ContactSolver::reverse::fill", Kokkos::RangePolicy<ExecSpace>( space, 0, m ),
        KOKKOS_LAMBDA( const Index s ) {
            const Index j = sj( s );
            if ( j < n )
                rslots( rev( j ) + Kokkos::atomic_fetch_add( &count( j ), Index( 1 ) ) ) = s;
        } );
    Kokkos::parallel_for(
        "rubble::ContactSolver::reverse::sort", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index j ) {
            insertionSort( rslots, rev( j ), rev( j + 1 ),
                           [&]( Index u, Index w ) { return id( si( u ) ) < id( si( w ) ); } );
        } );
}

template <class ExecSpace>
void ContactSolver<ExecSpace>::buildWallSlots( const ExecSpace& space, const ParticleState<MemSpace>& p, double t )
{
    const Index n = p.numOwned();
    const int n_walls = static_cast<int>( _params.walls.size() );
    auto walls = _walls;
    auto x = p.x;
    auto r = p.radius;
    auto id = p.id;
    const double skin = _skin;
    IndexView count( "rubble::ContactSolver::wall_count", n + 1 );
    Kokkos::parallel_for(
        "rubble::ContactSolver::walls::count", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index i ) {
            Index c = 0;
            for ( int w = 0; w < n_walls; ++w )
            {
                Vec3 nrm;
                double gap;
                walls( w ).geometry( load3( x, i ), t, nrm, gap );
                if ( gap < r( i ) + skin )
                    ++c;
            }
            count( i ) = c;
        } );
    ensureSize( _wall_offset, n + 1, "rubble::ContactSolver::wall_offset" );
    const Index m = exclusiveScan( space, count, _wall_offset, n );
    ensureSize( _wslot_wall, m, "rubble::ContactSolver::wslot_wall" );
    _wall_slots.resize( m );
    auto off = _wall_offset;
    auto ww = _wslot_wall;
    auto wk = _wall_slots.key;
    Kokkos::parallel_for(
        "rubble::ContactSolver::walls::fill", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index i ) {
            Index s = off( i );
            for ( int w = 0; w < n_walls; ++w )
            {
                Vec3 nrm;
                double gap;
                walls( w ).geometry( load3( x, i ), t, nrm, gap );
                if ( gap < r( i ) + skin )
                {
                    ww( s ) = w;
                    wk( s ) = ContactKey{ id( i ), kWallKeyTag + ParticleId( w ) };
                    ++s;
                }
            }
        } );
}

template <class ExecSpace>
void ContactSolver<ExecSpace>::carryHistory( const ExecSpace& space )
{
    const Index c = _carry_key.extent( 0 );
    Kokkos::UnorderedMap<ContactKey, Index, MemSpace> map( 2 * c + 16 );
    auto ck = _carry_key;
    auto ch = _carry_hist;
    Kokkos::parallel_for(
        "rubble::ContactSolver::history::insert", Kokkos::RangePolicy<ExecSpace>( space, 0, c ),
        KOKKOS_LAMBDA( const Index k ) { map.insert( ck( k ), k ); } );
    space.fence();
    if ( map.failed_insert() )
        throw std::runtime_error( "rubble internal error: contact-history map overflow" );
    lookupHistory( space, map, _pairs, ch, "rubble::ContactSolver::history::pairs" );
    lookupHistory( space, map, _wall_slots, ch, "rubble::ContactSolver::history::walls" );
}

template <class ExecSpace>
void ContactSolver<ExecSpace>::build( const ExecSpace& space, const ParticleState<MemSpace>& p, double t )
{
    // History to carry: an imported checkpoint if one is pending, else the touching contacts now.
    if ( !_import_pending )
    {
        const Index np = _pairs.size, nw = _wall_slots.size;
        Kokkos::View<Index*, MemSpace> flag( "rubble::ContactSolver::carry_flag", np + nw + 1 );
        auto pa = _pairs.active;
        auto wa = _wall_slots.active;
        Kokkos::parallel_for(
            "rubble::ContactSolver::carry::flag", Kokkos::RangePolicy<ExecSpace>( space, 0, np + nw ),
            KOKKOS_LAMBDA( const Index s ) { flag( s ) = s < np ? pa( s ) : wa( s - np ); } );
        Kokkos::View<Index*, MemSpace> pos( "rubble::ContactSolver::carry_pos", np + nw + 1 );
        const Index c = exclusiveScan( space, flag, pos, np + nw );
        Kokkos::View<ContactKey*, MemSpace> ck( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::carry_key" ),
                                                c );
        Kokkos::View<ContactHistory*, MemSpace> ch(
            Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::carry_hist" ), c );
        auto pk = _pairs.key;
        auto ph = _pairs.hist;
        auto wk = _wall_slots.key;
        auto wh = _wall_slots.hist;
        Kokkos::parallel_for(
            "rubble::ContactSolver::carry::fill", Kokkos::RangePolicy<ExecSpace>( space, 0, np + nw ),
            KOKKOS_LAMBDA( const Index s ) {
                if ( !flag( s ) )
                    return;
                ck( pos( s ) ) = s < np ? pk( s ) : wk( s - np );
                ch( pos( s ) ) = s < np ? ph( s ) : wh( s - np );
            } );
        _carry_key = ck;
        _carry_hist = ch;
    }
    _import_pending = false;

    buildCellList( space, p );
    buildPairs( space, p );
    buildWallSlots( space, p, t );
    carryHistory( space );
    // Slots start inactive until evaluated.
    ensureSize( _contact_count, p.numOwned(), "rubble::ContactSolver::contact_count" );
    Kokkos::deep_copy( space, Kokkos::subview( _pairs.active, Kokkos::make_pair( Index( 0 ), _pairs.size ) ), 0 );
    Kokkos::deep_copy( space, Kokkos::subview( _wall_slots.active, Kokkos::make_pair( Index( 0 ), _wall_slots.size ) ),
                       0 );
    _x_built =
        Vec3View( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::ContactSolver::x_built" ), p.size() );
    Kokkos::deep_copy( space, _x_built,
                       Kokkos::subview( p.x, Kokkos::make_pair( Index( 0 ), p.size() ), Kokkos::ALL ) );
    _t_built = t;
    _n_built = p.numOwned();
    _n_all_built = p.size();
    _valid = true;
    ++_stats.builds;
}

template <class ExecSpace>
void ContactSolver<ExecSpace>::evaluate( const ExecSpace& space, const ParticleState<MemSpace>& p, const Vec3View& v,
                                         const Vec3View& w, double t, double dt )
{
    const SpringDashpotSlider model( _params.material );
    auto x = p.x;
    auto r = p.radius;
    auto mass = p.mass;
    auto si = _slot_i;
    auto sj = _slot_j;
    auto hist = _pairs.hist;
    auto active = _pairs.active;
    auto out = _pairs.out;
    double max_overlap = 0.0;
    Index n_touch = 0;
    // The generic kernel: geometry -> model -> per-slot force and torques.
    Kokkos::parallel_reduce(
        "rubble::ContactSolver::forces::pairs", Kokkos::RangePolicy<ExecSpace>( space, 0, _pairs.size ),
        KOKKOS_LAMBDA( const Index s, double& mo, Index& nt ) {
            const Index i = si( s ), j = sj( s );
            const ContactPoint c = pairContact( load3( x, i ), load3( x, j ), r( i ), r( j ), mass( i ), mass( j ),
                                                load3( v, i ), load3( v, j ), load3( w, i ), load3( w, j ) );
            if ( c.overlap > 0.0 )
            {
                out( s ) = model.evaluate( c, dt, hist( s ) );
                active( s ) = 1;
                ++nt;
                if ( c.overlap > mo )
                    mo = c.overlap;
            }
            else
            {
                hist( s ) = ContactHistory(); // the contact ended: its springs are gone
                active( s ) = 0;
            }
        },
        Kokkos::Max<double>( max_overlap ), n_touch );
    auto walls = _walls;
    auto wslot_wall = _wslot_wall;
    auto whist = _wall_slots.hist;
    auto wactive = _wall_slots.active;
    auto wout = _wall_slots.out;
    auto woff = _wall_offset;
    const Index n = p.numOwned();
    double max_wall_overlap = 0.0;
    Index n_wall_touch = 0;
    if ( _wall_slots.size > 0 )
        Kokkos::parallel_reduce(
            "rubble::ContactSolver::forces::walls", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
            KOKKOS_LAMBDA( const Index i, double& mo, Index& nt ) {
                for ( Index s = woff( i ); s < woff( i + 1 ); ++s )
                {
                    const Wall& wall = walls( wslot_wall( s ) );
                    Vec3 nrm;
                    double gap;
                    wall.geometry( load3( x, i ), t, nrm, gap );
                    const ContactPoint c =
                        wallContact( nrm, gap, r( i ), mass( i ), load3( v, i ), load3( w, i ), wall.velocity( t ) );
                    if ( c.overlap > 0.0 )
                    {
                        wout( s ) = model.evaluate( c, dt, whist( s ) );
                        wactive( s ) = 1;
                        ++nt;
                        if ( c.overlap > mo )
                            mo = c.overlap;
                    }
                    else
                    {
                        whist( s ) = ContactHistory();
                        wactive( s ) = 0;
                    }
                }
            },
            Kokkos::Max<double>( max_wall_overlap ), n_wall_touch );
    _stats.pair_contacts = n_touch;
    _stats.wall_contacts = n_wall_touch;
    _stats.max_overlap = std::max( max_overlap, max_wall_overlap );

    // Gather, per particle in a fixed order: slots it owns, slots it is partner of, its wall slots.
    auto own = _own_offset;
    auto rev = _rev_offset;
    auto rslots = _rev_slots;
    auto f = p.force;
    auto tq = p.torque;
    auto count = _contact_count;
    Kokkos::parallel_for(
        "rubble::ContactSolver::forces::gather", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index k ) {
            Vec3 fk, tk;
            int c = 0;
            for ( Index s = own( k ); s < own( k + 1 ); ++s )
                if ( active( s ) )
                {
                    fk += out( s ).force_i;
                    tk += out( s ).torque_i;
                    ++c;
                }
            for ( Index a = rev( k ); a < rev( k + 1 ); ++a )
            {
                const Index s = rslots( a );
                if ( active( s ) )
                {
                    fk -= out( s ).force_i;
                    tk += out( s ).torque_j;
                    ++c;
                }
            }
            for ( Index s = woff( k ); s < woff( k + 1 ); ++s )
                if ( wactive( s ) )
                {
                    fk += wout( s ).force_i;
                    tk += wout( s ).torque_i;
                    ++c;
                }
            for ( int d = 0; d < 3; ++d )
            {
                f( k, d ) += fk[d];
                tq( k, d ) += tk[d];
            }
            count( k ) = c;
        } );
}

template <class ExecSpace>
void ContactSolver<ExecSpace>::addForces( const ExecSpace& space, const ParticleState<MemSpace>& p, const Vec3View& v,
                                          const Vec3View& w, double t, double dt )
{
    if ( needsRebuild( space, p, t ) )
        build( space, p, t );
    evaluate( space, p, v, w, t, dt );
}

namespace
{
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

// The touching slots of a list (host copies of its keys in `key`), in canonical order (by key:
// pairs by (id_i, id_j), walls by (wall, id)), independent of when the list was built.
template <class Slots>
std::vector<Index> touchingOrder( const Slots& slots, bool wall_order, std::vector<ContactKey>& key )
{
    const Index m = slots.size;
    std::vector<Index> order;
    if ( m == 0 )
        return order;
    key = toHost<ContactKey>( slots.key, m );
    const auto active = toHost<std::uint8_t>( slots.active, m );
    for ( Index s = 0; s < m; ++s )
        if ( active[s] )
            order.push_back( s );
    std::sort( order.begin(), order.end(),
               [&]( Index x, Index y )
               {
                   const ContactKey &a = key[x], &b = key[y];
                   if ( wall_order )
                       return a.b != b.b ? a.b < b.b : a.a < b.a;
                   return a.a != b.a ? a.a < b.a : a.b < b.b;
               } );
    return order;
}

// f(key, history) for each touching slot, in canonical order.
template <class Slots, class F>
void forEachTouching( const Slots& slots, bool wall_order, F&& f )
{
    std::vector<ContactKey> key;
    const auto order = touchingOrder( slots, wall_order, key );
    if ( order.empty() )
        return;
    const auto hist = toHost<ContactHistory>( slots.hist, slots.size );
    for ( Index s : order )
        f( key[s], hist[s] );
}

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
PairHistoryTable ContactSolver<ExecSpace>::exportPairHistory() const
{
    PairHistoryTable t;
    forEachTouching( _pairs, false,
                     [&]( const ContactKey& k, const ContactHistory& h )
                     {
                         t.id_pair.insert( t.id_pair.end(), { k.a, k.b } );
                         pushHistory( t, h );
                     } );
    return t;
}

template <class ExecSpace>
typename ContactSolver<ExecSpace>::PairForceTable ContactSolver<ExecSpace>::exportPairForces() const
{
    PairForceTable t;
    std::vector<ContactKey> key;
    const auto order = touchingOrder( _pairs, false, key );
    if ( order.empty() )
        return t;
    const Index m = _pairs.size;
    const auto out = toHost<ContactResult>( _pairs.out, m );
    const auto si = toHost<Index>( _slot_i, m );
    const auto sj = toHost<Index>( _slot_j, m );
    for ( Index s : order )
    {
        t.i.push_back( si[s] );
        t.j.push_back( sj[s] );
        t.force_i.insert( t.force_i.end(), { out[s].force_i.x, out[s].force_i.y, out[s].force_i.z } );
    }
    return t;
}

template <class ExecSpace>
WallHistoryTable ContactSolver<ExecSpace>::exportWallHistory() const
{
    WallHistoryTable t;
    forEachTouching( _wall_slots, true,
                     [&]( const ContactKey& k, const ContactHistory& h )
                     {
                         t.wall_index.push_back( k.b - kWallKeyTag );
                         t.particle_id.push_back( k.a );
                         pushHistory( t, h );
                     } );
    return t;
}

template <class ExecSpace>
void ContactSolver<ExecSpace>::importHistory( const PairHistoryTable& pairs, const WallHistoryTable& walls )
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
    _carry_key = Kokkos::create_mirror_view_and_copy( MemSpace(), hk );
    _carry_hist = Kokkos::create_mirror_view_and_copy( MemSpace(), hh );
    _import_pending = true;
    _valid = false;
}

template <class ExecSpace>
bool ContactSolver<ExecSpace>::findPairHistory( ParticleId a, ParticleId b, ContactHistory& h ) const
{
    const auto t = exportPairHistory();
    for ( std::size_t k = 0; k < t.size(); ++k )
        if ( ( t.id_pair[2 * k] == a && t.id_pair[2 * k + 1] == b ) ||
             ( t.id_pair[2 * k] == b && t.id_pair[2 * k + 1] == a ) )
        {
            h = ContactHistory{ readVec3( t.delta_s, k ), readVec3( t.delta_t, k ), readVec3( t.delta_r, k ),
                                readVec3( t.normal_prev, k ) };
            return true;
        }
    return false;
}

#ifdef KOKKOS_ENABLE_SERIAL
template class ContactSolver<Kokkos::Serial>;
#endif
#ifdef KOKKOS_ENABLE_OPENMP
template class ContactSolver<Kokkos::OpenMP>;
#endif
#ifdef KOKKOS_ENABLE_CUDA
template class ContactSolver<Kokkos::Cuda>;
#endif
#ifdef KOKKOS_ENABLE_HIP
template class ContactSolver<Kokkos::Experimental::HIP>;
#endif
} // namespace rubble
