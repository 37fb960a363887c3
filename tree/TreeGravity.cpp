#include "TreeGravity.hpp"

#include "TreeWalk.hpp"
#include "core/Morton.hpp"

#include "core/DeviceAlgorithms.hpp"

#include <Kokkos_Sort.hpp>

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <vector>

namespace rubble
{
namespace
{
KOKKOS_INLINE_FUNCTION int shiftOf( int level ) { return 3 * ( kMortonBits - level ); }

template <class ExecSpace, class View>
Index scanCounts( const ExecSpace& space, const View& counts, const View& offsets, Index n )
{
    Index total = 0;
    Kokkos::parallel_scan(
        "rubble::TreeGravity::scan", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index i, Index& sum, const bool final ) {
            if ( final )
                offsets( i ) = sum;
            sum += counts( i );
        },
        total );
    return total;
}

// m (3 d d - d^2 I) added to q.
KOKKOS_INLINE_FUNCTION void addQuadrupole( double q[6], double m, const Vec3& d )
{
    const double d2 = norm2( d );
    q[0] += m * ( 3 * d.x * d.x - d2 );
    q[1] += m * ( 3 * d.y * d.y - d2 );
    q[2] += m * ( 3 * d.z * d.z - d2 );
    q[3] += m * 3 * d.x * d.y;
    q[4] += m * 3 * d.x * d.z;
    q[5] += m * 3 * d.y * d.z;
}
} // namespace

template <class ExecSpace>
void TreeGravity<ExecSpace>::sortByMorton( const ExecSpace& space, const ParticleState<MemSpace>& p )
{
    const Index n = p.size();
    _n = n;
    auto x = p.x;
    for ( int d = 0; d < 3; ++d )
    {
        double lo = 0, hi = 0;
        Kokkos::parallel_reduce(
            "rubble::TreeGravity::bounds", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
            KOKKOS_LAMBDA( const Index i, double& l, double& h ) {
                if ( x( i, d ) < l )
                    l = x( i, d );
                if ( x( i, d ) > h )
                    h = x( i, d );
            },
            Kokkos::Min<double>( lo ), Kokkos::Max<double>( hi ) );
        _lo[d] = lo;
        _side = d == 0 ? hi - lo : std::max( _side, hi - lo );
    }
    _side = _side > 0 ? _side * ( 1.0 + 1e-9 ) : 1.0;
    const double lo0 = _lo[0], lo1 = _lo[1], lo2 = _lo[2], inv = 1.0 / _side;
    _code = Kokkos::View<std::uint64_t*, MemSpace>(
        Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::tree::code" ), n );
    auto code = _code;
    Kokkos::parallel_for(
        "rubble::TreeGravity::morton", Kokkos::RangePolicy<ExecSpace>( space, 0, n ), KOKKOS_LAMBDA( const Index i ) {
            code( i ) = mortonCode( mortonCoordinate( x( i, 0 ), lo0, inv ), mortonCoordinate( x( i, 1 ), lo1, inv ),
                                    mortonCoordinate( x( i, 2 ), lo2, inv ) );
        } );
    // Sort (Kokkos BinSort; a radix sort can replace it on GPUs), then break ties by index so that
    // the order, and everything after it, is deterministic.
    _order = IndexView( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::tree::order" ), n );
    auto order = _order;
    if ( n > 0 )
    {
        std::uint64_t cmin = 0, cmax = 0;
        Kokkos::parallel_reduce(
            "rubble::TreeGravity::code_bounds", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
            KOKKOS_LAMBDA( const Index i, std::uint64_t& l, std::uint64_t& h ) {
                if ( code( i ) < l )
                    l = code( i );
                if ( code( i ) > h )
                    h = code( i );
            },
            Kokkos::Min<std::uint64_t>( cmin ), Kokkos::Max<std::uint64_t>( cmax ) );
        using Op = Kokkos::BinOp1D<Kokkos::View<std::uint64_t*, MemSpace>>;
        Kokkos::BinSort<Kokkos::View<std::uint64_t*, MemSpace>, Op> sorter(
            code, Op( static_cast<int>( n / 2 + 1 ), cmin, cmax ), true );
        sorter.create_permute_vector();
        auto perm = sorter.get_permute_vector();
        Kokkos::parallel_for(
            "rubble::TreeGravity::order", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
            KOKKOS_LAMBDA( const Index k ) { order( k ) = static_cast<Index>( perm( k ) ); } );
        sorter.sort( code );
        Kokkos::parallel_for(
            "rubble::TreeGravity::ties", Kokkos::RangePolicy<ExecSpace>( space, 0, n ), KOKKOS_LAMBDA( const Index k ) {
                if ( k > 0 && code( k - 1 ) == code( k ) )
                    return; // not the start of a run
                Index e = k + 1;
                while ( e < n && code( e ) == code( k ) )
                    ++e;
                insertionSort( order, k, e, []( Index u, Index w ) { return u < w; } );
            } );
    }
    _xs = Vec3View( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::tree::x" ), n );
    _ms = ScalarView( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::tree::m" ), n );
    _rs = ScalarView( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::tree::r" ), n );
    auto xs = _xs;
    auto ms = _ms;
    auto rs = _rs;
    auto m = p.mass;
    auto r = p.radius;
    Kokkos::parallel_for(
        "rubble::TreeGravity::gather", Kokkos::RangePolicy<ExecSpace>( space, 0, n ), KOKKOS_LAMBDA( const Index k ) {
            const Index i = order( k );
            for ( int d = 0; d < 3; ++d )
                xs( k, d ) = x( i, d );
            ms( k ) = m( i );
            rs( k ) = r( i );
        } );
}

template <class ExecSpace>
void TreeGravity<ExecSpace>::buildHierarchy( const ExecSpace& space )
{
    const Index n = _n;
    const Index leaf_size = static_cast<Index>( _params.leaf_size );
    Index capacity = 2 * ( n / leaf_size + 1 ) + 64;
    auto allocate = [&]( Index cap )
    {
        Kokkos::resize( _begin, cap );
        Kokkos::resize( _end, cap );
        Kokkos::resize( _first_child, cap );
        Kokkos::resize( _n_children, cap );
        Kokkos::resize( _level, cap );
        Kokkos::resize( _prefix, cap );
    };
    allocate( capacity );
    Kokkos::deep_copy( space, Kokkos::subview( _begin, 0 ), Index( 0 ) );
    Kokkos::deep_copy( space, Kokkos::subview( _end, 0 ), n );
    Kokkos::deep_copy( space, Kokkos::subview( _level, 0 ), 0 );
    Kokkos::deep_copy( space, Kokkos::subview( _prefix, 0 ), std::uint64_t( 0 ) );
    _level_offset = { 0, 1 };
    auto code = _code;
    for ( int level = 0;; ++level )
    {
        const Index lo = _level_offset[level], hi = _level_offset[level + 1];
        const Index count_n = hi - lo;
        IndexView counts( "rubble::tree::child_count", count_n ), offsets( "rubble::tree::child_offset", count_n );
        auto begin = _begin;
        auto end = _end;
        const int child_shift = level < kMortonBits ? shiftOf( level + 1 ) : 0;
        const bool deepest = level >= kMortonBits;
        // count: distinct child prefixes in each node's (sorted) range; leaves have none.
        Kokkos::parallel_for(
            "rubble::TreeGravity::hierarchy::count", Kokkos::RangePolicy<ExecSpace>( space, 0, count_n ),
            KOKKOS_LAMBDA( const Index k ) {
                const Index node = lo + k;
                Index c = 0;
                if ( !deepest && end( node ) - begin( node ) > leaf_size )
                    for ( Index a = begin( node ); a < end( node ); ++a )
                        c += ( a == begin( node ) || ( code( a ) >> child_shift ) != ( code( a - 1 ) >> child_shift ) );
                counts( k ) = c;
            } );
        const Index new_nodes = scanCounts( space, counts, offsets, count_n );
        if ( hi + new_nodes > capacity )
        {
            capacity = 2 * ( hi + new_nodes );
            allocate( capacity );
            begin = _begin;
            end = _end;
        }
        auto first_child = _first_child;
        auto n_children = _n_children;
        auto lvl = _level;
        auto prefix = _prefix;
        // fill: children in Morton order.
        Kokkos::parallel_for(
            "rubble::TreeGravity::hierarchy::fill", Kokkos::RangePolicy<ExecSpace>( space, 0, count_n ),
            KOKKOS_LAMBDA( const Index k ) {
                const Index node = lo + k;
                n_children( node ) = counts( k );
                first_child( node ) = hi + offsets( k );
                if ( counts( k ) == 0 )
                    return;
                Index child = hi + offsets( k );
                for ( Index a = begin( node ); a < end( node ); ++a )
                {
                    if ( a == begin( node ) || ( code( a ) >> child_shift ) != ( code( a - 1 ) >> child_shift ) )
                    {
                        if ( a != begin( node ) )
                            end( child++ ) = a;
                        begin( child ) = a;
                        lvl( child ) = level + 1;
                        prefix( child ) = code( a ) >> child_shift;
                    }
                }
                end( child ) = end( node );
            } );
        if ( new_nodes == 0 )
            break;
        _level_offset.push_back( hi + new_nodes );
    }
    const Index total = _level_offset.back();
    _stats.nodes = total;
    _stats.depth = static_cast<int>( _level_offset.size() ) - 2;
    auto n_children = _n_children;
    Index n_leaves = 0;
    Kokkos::parallel_reduce(
        "rubble::TreeGravity::leaves::count", Kokkos::RangePolicy<ExecSpace>( space, 0, total ),
        KOKKOS_LAMBDA( const Index k, Index& c ) { c += n_children( k ) == 0; }, n_leaves );
    _stats.leaves = n_leaves;
    // Walk groups: the children of nodes holding more than group_size particles that hold at most
    // that many, or are leaves (and the root when it is one of those): every particle in one group.
    const Index group_size = static_cast<Index>( std::max( _params.group_size, _params.leaf_size ) );
    IndexView is_group( "rubble::tree::is_group", total ), group_pos( "rubble::tree::group_pos", total );
    auto begin = _begin;
    auto end = _end;
    auto first_child = _first_child;
    Kokkos::parallel_for(
        "rubble::TreeGravity::groups::flag", Kokkos::RangePolicy<ExecSpace>( space, 0, total ),
        KOKKOS_LAMBDA( const Index k ) {
            if ( k == 0 && ( end( 0 ) - begin( 0 ) <= group_size || n_children( 0 ) == 0 ) )
                is_group( 0 ) = 1;
            if ( end( k ) - begin( k ) <= group_size || n_children( k ) == 0 )
                return;
            for ( Index c = first_child( k ); c < first_child( k ) + n_children( k ); ++c )
                if ( end( c ) - begin( c ) <= group_size || n_children( c ) == 0 )
                    is_group( c ) = 1;
        } );
    const Index n_groups = scanCounts( space, is_group, group_pos, total );
    _groups = IndexView( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::tree::groups" ), n_groups );
    auto groups = _groups;
    Kokkos::parallel_for(
        "rubble::TreeGravity::groups::fill", Kokkos::RangePolicy<ExecSpace>( space, 0, total ),
        KOKKOS_LAMBDA( const Index k ) {
            if ( is_group( k ) )
                groups( group_pos( k ) ) = k;
        } );
    _stats.groups = n_groups;
}

template <class ExecSpace>
void TreeGravity<ExecSpace>::upwardPass( const ExecSpace& space )
{
    const Index total = _level_offset.back();
    _mass = ScalarView( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::tree::mass" ), total );
    _delta = ScalarView( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::tree::delta" ), total );
    _com = Vec3View( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::tree::com" ), total );
    _quad = Kokkos::View<double* [6], MemSpace>(
        Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::tree::quad" ), total );
    auto mass = _mass;
    auto delta = _delta;
    auto com = _com;
    auto quad = _quad;
    auto begin = _begin;
    auto end = _end;
    auto first_child = _first_child;
    auto n_children = _n_children;
    auto prefix = _prefix;
    auto lvl = _level;
    auto xs = _xs;
    auto ms = _ms;
    const double lo0 = _lo[0], lo1 = _lo[1], lo2 = _lo[2], side = _side;
    for ( int level = static_cast<int>( _level_offset.size() ) - 2; level >= 0; --level )
    {
        Kokkos::parallel_for(
            "rubble::TreeGravity::upward",
            Kokkos::RangePolicy<ExecSpace>( space, _level_offset[level], _level_offset[level + 1] ),
            KOKKOS_LAMBDA( const Index node ) {
                double m = 0;
                Vec3 mx;
                const bool leaf = n_children( node ) == 0;
                const Index a0 = leaf ? begin( node ) : first_child( node );
                const Index a1 = leaf ? end( node ) : first_child( node ) + n_children( node );
                for ( Index a = a0; a < a1; ++a )
                {
                    const double ma = leaf ? ms( a ) : mass( a );
                    m += ma;
                    mx += ma * ( leaf ? load3( xs, a ) : load3( com, a ) );
                }
                // Geometric centre of the cell from its Morton prefix.
                const double size = side / double( std::uint64_t( 1 ) << lvl( node ) );
                const std::uint64_t pfx = prefix( node );
                const Vec3 centre( lo0 + ( double( compactBits3( pfx ) ) + 0.5 ) * size,
                                   lo1 + ( double( compactBits3( pfx >> 1 ) ) + 0.5 ) * size,
                                   lo2 + ( double( compactBits3( pfx >> 2 ) ) + 0.5 ) * size );
                const Vec3 c = m > 0 ? ( 1.0 / m ) * mx : centre;
                double q[6] = { 0, 0, 0, 0, 0, 0 };
                for ( Index a = a0; a < a1; ++a )
                {
                    if ( leaf )
                        addQuadrupole( q, ms( a ), load3( xs, a ) - c );
                    else
                    {
                        addQuadrupole( q, mass( a ), load3( com, a ) - c ); // parallel-axis shift
                        for ( int k = 0; k < 6; ++k )
                            q[k] += quad( a, k );
                    }
                }
                mass( node ) = m;
                store3( com, node, c );
                for ( int k = 0; k < 6; ++k )
                    quad( node, k ) = q[k];
                delta( node ) = norm( c - centre );
            } );
    }
}

template <class ExecSpace>
void TreeGravity<ExecSpace>::walk( const ExecSpace& space, const ParticleState<MemSpace>& p, const Vec3View& acc,
                                   const ScalarView& phi )
{
    const Index n = _n;
    TreeWalkKernel<ExecSpace> kernel;
    std::vector<std::size_t> slot_offset;
    const bool shared = _comm && _comm->parallel();
    kernel.groups = shared ? rankGroups( slot_offset ) : _groups;
    kernel.begin = _begin;
    kernel.end = _end;
    kernel.first_child = _first_child;
    kernel.n_children = _n_children;
    kernel.level = _level;
    kernel.mass = _mass;
    kernel.delta = _delta;
    kernel.com = _com;
    kernel.quad = _quad;
    kernel.xs = _xs;
    kernel.ms = _ms;
    kernel.rs = _rs;
    kernel.side = _side;
    kernel.inv_theta = 1.0 / _params.theta;
    kernel.G = _law.G;
    kernel.acc_s = Vec3View( "rubble::tree::acc_sorted", n );
    kernel.phi_s = ScalarView( "rubble::tree::phi_sorted", n );
    double interactions = 0;
    Kokkos::parallel_reduce( "rubble::TreeGravity::walk", kernel.policy( space ), kernel, interactions );
    _stats.interactions = interactions; // this rank's
    if ( shared )
        gatherSorted( kernel.acc_s, kernel.phi_s, slot_offset );
    auto order = _order;
    auto acc_s = kernel.acc_s;
    auto phi_s = kernel.phi_s;
    const Index n_owned = p.numOwned();
    Kokkos::parallel_for(
        "rubble::TreeGravity::scatter", Kokkos::RangePolicy<ExecSpace>( space, 0, n ), KOKKOS_LAMBDA( const Index k ) {
            const Index i = order( k );
            if ( i < n_owned )
            {
                for ( int d = 0; d < 3; ++d )
                    acc( i, d ) = acc_s( k, d );
                phi( i ) = phi_s( k );
            }
        } );
}

template <class ExecSpace>
typename TreeGravity<ExecSpace>::IndexView TreeGravity<ExecSpace>::rankGroups( std::vector<std::size_t>& offset ) const
{
    // Groups in slot order (they cover [0, n) without overlap), then cut where the running count of
    // particles passes r n / P: rank r walks the groups whose first slot lies in its share.
    auto groups = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _groups );
    auto begin = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), _begin );
    std::vector<Index> by_slot( groups.data(), groups.data() + groups.extent( 0 ) );
    std::sort( by_slot.begin(), by_slot.end(), [&]( Index a, Index b ) { return begin( a ) < begin( b ); } );
    const int ranks = _comm->size(), me = _comm->rank();
    offset.assign( ranks + 1, _n );
    offset[0] = 0;
    std::vector<Index> mine;
    int r = 0;
    for ( const Index g : by_slot )
    {
        const std::size_t b = begin( g );
        while ( r + 1 < ranks && b >= ( std::size_t( _n ) * std::size_t( r + 1 ) ) / std::size_t( ranks ) )
            offset[++r] = b;
        if ( r == me )
            mine.push_back( g );
    }
    for ( int k = r + 1; k < ranks; ++k )
        offset[k] = _n;
    IndexView out( Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::tree::rank_groups" ), mine.size() );
    auto h = Kokkos::create_mirror_view( out );
    std::copy( mine.begin(), mine.end(), h.data() );
    Kokkos::deep_copy( out, h );
    return out;
}

template <class ExecSpace>
void TreeGravity<ExecSpace>::gatherSorted( const Vec3View& acc_s, const ScalarView& phi_s,
                                           const std::vector<std::size_t>& offset ) const
{
    // Host rows (a_x, a_y, a_z, phi per slot), gathered in place by slot ranges.
    auto a = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), acc_s );
    auto p = Kokkos::create_mirror_view_and_copy( Kokkos::HostSpace(), phi_s );
    std::vector<double>& rows = _gather_rows; // kept: a fresh megabyte buffer a refresh costs page faults
    rows.resize( 4 * std::size_t( _n ) );
    for ( std::size_t k = 0; k < std::size_t( _n ); ++k )
    {
        for ( int d = 0; d < 3; ++d )
            rows[4 * k + d] = a( k, d );
        rows[4 * k + 3] = p( k );
    }
    std::vector<std::size_t> offset4( offset.size() );
    for ( std::size_t k = 0; k < offset.size(); ++k )
        offset4[k] = 4 * offset[k];
    _comm->allgatherInPlace( rows.data(), offset4 );
    for ( std::size_t k = 0; k < std::size_t( _n ); ++k )
    {
        for ( int d = 0; d < 3; ++d )
            a( k, d ) = rows[4 * k + d];
        p( k ) = rows[4 * k + 3];
    }
    Kokkos::deep_copy( acc_s, a );
    Kokkos::deep_copy( phi_s, p );
}

template <class ExecSpace>
void TreeGravity<ExecSpace>::compute( const ExecSpace& space, const ParticleState<MemSpace>& p, const Vec3View& acc,
                                      const ScalarView& phi )
{
    if ( !( _params.theta > 0 ) || _params.leaf_size < 1 )
        throw std::invalid_argument( "TreeGravity: theta must be > 0 and leaf_size >= 1" );
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    sortByMorton( space, p );
    if ( _n == 0 )
        return;
    buildHierarchy( space );
    upwardPass( space );
    space.fence();
    const auto t1 = Clock::now();
    walk( space, p, acc, phi );
    space.fence();
    _stats.build_seconds = std::chrono::duration<double>( t1 - t0 ).count();
    _stats.walk_seconds = std::chrono::duration<double>( Clock::now() - t1 ).count();
}

#ifdef KOKKOS_ENABLE_SERIAL
template class TreeGravity<Kokkos::Serial>;
#endif
#ifdef KOKKOS_ENABLE_OPENMP
template class TreeGravity<Kokkos::OpenMP>;
#endif
#ifdef KOKKOS_ENABLE_CUDA
template class TreeGravity<Kokkos::Cuda>;
#endif
#ifdef KOKKOS_ENABLE_HIP
template class TreeGravity<Kokkos::Experimental::HIP>;
#endif
} // namespace rubble
