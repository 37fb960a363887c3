#include "TreeGravity.hpp"

#include "Morton.hpp"

#include "core/DeviceAlgorithms.hpp"

#include <Kokkos_Sort.hpp>

#include <chrono>
#include <stdexcept>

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

// A cell's pull at a point x: R = x - com, mass m, traceless quadrupole Q = sum m (3 d d - d^2 I)
// about its centre of mass:
//   phi = -G m / |R| - G (R.Q.R) / (2 |R|^5)
//   a   = -G m R / |R|^3 + G [Q R / |R|^5 - 5/2 (R.Q.R) R / |R|^7]
// From the walk's structure-of-arrays list l (fields x, y, z, m, qxx, qyy, qzz, qxy, qxz, qyz, each
// `stride` long), entry c, at the point (x, y, z).
template <class List>
KOKKOS_INLINE_FUNCTION void cellTerm( const List& l, Index c, Index stride, double G, double x, double y, double z,
                                      double& ax, double& ay, double& az, double& ph )
{
    const double Rx = x - l( c ), Ry = y - l( stride + c ), Rz = z - l( 2 * stride + c );
    const double m = l( 3 * stride + c );
    const double qxx = l( 4 * stride + c ), qyy = l( 5 * stride + c ), qzz = l( 6 * stride + c ),
                 qxy = l( 7 * stride + c ), qxz = l( 8 * stride + c ), qyz = l( 9 * stride + c );
    const double r2 = Rx * Rx + Ry * Ry + Rz * Rz;
    const double inv_r = 1.0 / Kokkos::Experimental::sqrt( r2 );
    const double inv_r2 = inv_r * inv_r, inv_r3 = inv_r * inv_r2, inv_r5 = inv_r3 * inv_r2;
    const double qrx = qxx * Rx + qxy * Ry + qxz * Rz, qry = qxy * Rx + qyy * Ry + qyz * Rz,
                 qrz = qxz * Rx + qyz * Ry + qzz * Rz;
    const double rqr = Rx * qrx + Ry * qry + Rz * qrz;
    const double radial = -G * m * inv_r3 - 2.5 * G * rqr * inv_r5 * inv_r2, gq = G * inv_r5;
    ax += radial * Rx + gq * qrx;
    ay += radial * Ry + gq * qry;
    az += radial * Rz + gq * qrz;
    ph -= G * m * inv_r + 0.5 * G * rqr * inv_r5;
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
    Vec3View acc_s( "rubble::tree::acc_sorted", n );
    ScalarView phi_s( "rubble::tree::phi_sorted", n );
    auto groups = _groups;
    auto begin = _begin;
    auto end = _end;
    auto first_child = _first_child;
    auto n_children = _n_children;
    auto lvl = _level;
    auto mass = _mass;
    auto delta = _delta;
    auto com = _com;
    auto quad = _quad;
    auto xs = _xs;
    auto ms = _ms;
    auto rs = _rs;
    const double side = _side, inv_theta = 1.0 / _params.theta, G = _law.G;

    // One team per walk group (a node of at most group_size particles). The team's lists live in scratch memory, as
    // structure-of-arrays copies: accepted cells (com, mass, quadrupole: 10 doubles) and the particles of opened leaves
    // (position, radius, G m, sorted index as a double: 6 values). The traversal (one thread) fills them until
    // one is full; then each particle of the group (the team's threads share them) sums both lists
    // in kLanes independent partial sums, added in a fixed order at the end, so that the loops
    // vectorise on CPUs without reordering anything non-deterministically; then the traversal goes
    // on from its saved stack. A cell's data is read from the tree once per group. Leaves larger
    // than kLeafCopy (coincident particles at the deepest level) go to a range list, summed directly.
    using Policy = Kokkos::TeamPolicy<ExecSpace>;
    using Member = typename Policy::member_type;
    using Scratch = typename ExecSpace::scratch_memory_space;
    using ScratchD = Kokkos::View<double*, Scratch, Kokkos::MemoryTraits<Kokkos::Unmanaged>>;
    using ScratchI = Kokkos::View<Index*, Scratch, Kokkos::MemoryTraits<Kokkos::Unmanaged>>;
    constexpr bool kHost = Kokkos::SpaceAccessibility<Kokkos::HostSpace, MemSpace>::accessible;
    // (~47 KB of lists per team on the host, ~24 KB on GPUs, within the 48 KB of shared memory.)
    constexpr Index kCells = kHost ? 256 : 128, kParts = kHost ? 512 : 256, kLeafCopy = 64, kRanges = 32, kStack = 256;
    constexpr int kLanes = kHost ? 8 : 1;
    const std::size_t bytes = ScratchD::shmem_size( 10 * kCells ) + ScratchD::shmem_size( 6 * kParts ) +
                              ScratchI::shmem_size( 2 * kRanges ) + ScratchI::shmem_size( kStack ) +
                              ScratchI::shmem_size( 4 );
    Policy policy( space, static_cast<int>( groups.extent( 0 ) ), kHost ? 1 : 32 );
    double interactions = 0;
    Kokkos::parallel_reduce(
        "rubble::TreeGravity::walk", policy.set_scratch_size( 0, Kokkos::PerTeam( bytes ) ),
        KOKKOS_LAMBDA( const Member& team, double& count ) {
            const Index group = groups( team.league_rank() );
            const Index b = begin( group ), e = end( group );
            ScratchD cell( team.team_scratch( 0 ), 10 * kCells );
            ScratchD part( team.team_scratch( 0 ), 6 * kParts );
            ScratchI range( team.team_scratch( 0 ), 2 * kRanges );
            ScratchI stack( team.team_scratch( 0 ), kStack );
            ScratchI state( team.team_scratch( 0 ), 4 ); // stack top, cells, particles, ranges
            Vec3 lo = load3( xs, b ), hi = lo;
            for ( Index k = b + 1; k < e; ++k )
                for ( int d = 0; d < 3; ++d )
                {
                    lo[d] = xs( k, d ) < lo[d] ? xs( k, d ) : lo[d];
                    hi[d] = xs( k, d ) > hi[d] ? xs( k, d ) : hi[d];
                }
            Kokkos::single( Kokkos::PerTeam( team ),
                            [&]()
                            {
                                stack( 0 ) = 0;
                                state( 0 ) = 1;
                            } );
            team.team_barrier();
            for ( ;; )
            {
                Kokkos::single( Kokkos::PerTeam( team ),
                                [&]()
                                {
                                    Index top = state( 0 ), nc = 0, np = 0, nr = 0;
                                    while ( top > 0 )
                                    {
                                        const Index node = stack( --top );
                                        if ( mass( node ) == 0.0 )
                                            continue;
                                        const Vec3 c = load3( com, node );
                                        Vec3 gap;
                                        for ( int d = 0; d < 3; ++d )
                                            gap[d] =
                                                c[d] < lo[d] ? lo[d] - c[d] : ( c[d] > hi[d] ? c[d] - hi[d] : 0.0 );
                                        const double size = side / double( std::uint64_t( 1 ) << lvl( node ) );
                                        const double open = size * inv_theta + delta( node );
                                        const Index count_in = end( node ) - begin( node );
                                        // (The group's own nodes overlap its box, gap 0: they are always opened.)
                                        if ( norm2( gap ) > open * open )
                                        {
                                            if ( nc == kCells )
                                            {
                                                ++top; // full: this node starts the next round
                                                break;
                                            }
                                            for ( int d = 0; d < 3; ++d )
                                                cell( d * kCells + nc ) = c[d];
                                            cell( 3 * kCells + nc ) = mass( node );
                                            for ( int q = 0; q < 6; ++q )
                                                cell( ( 4 + q ) * kCells + nc ) = quad( node, q );
                                            ++nc;
                                        }
                                        else if ( n_children( node ) == 0 && count_in <= kLeafCopy )
                                        {
                                            if ( np + count_in > kParts )
                                            {
                                                ++top;
                                                break;
                                            }
                                            for ( Index j = begin( node ); j < end( node ); ++j, ++np )
                                            {
                                                for ( int d = 0; d < 3; ++d )
                                                    part( d * kParts + np ) = xs( j, d );
                                                part( 3 * kParts + np ) = rs( j );
                                                part( 4 * kParts + np ) = G * ms( j );
                                                part( 5 * kParts + np ) =
                                                    double( j ); // (a double: compared in the vector loop)
                                            }
                                        }
                                        else if ( n_children( node ) == 0 )
                                        {
                                            if ( nr == kRanges )
                                            {
                                                ++top;
                                                break;
                                            }
                                            range( 2 * nr ) = begin( node );
                                            range( 2 * nr + 1 ) = end( node );
                                            ++nr;
                                        }
                                        else // children in reverse so that they are visited in Morton order
                                            for ( Index ch = first_child( node ) + n_children( node );
                                                  ch > first_child( node ); --ch )
                                                if ( top < kStack )
                                                    stack( top++ ) = ch - 1;
                                    }
                                    state( 0 ) = top;
                                    state( 1 ) = nc;
                                    state( 2 ) = np;
                                    state( 3 ) = nr;
                                } );
                team.team_barrier();
                const Index top = state( 0 ), nc = state( 1 ), np = state( 2 ), nr = state( 3 );
                double partners = double( nc + np );
                for ( Index r = 0; r < nr; ++r )
                    partners += double( range( 2 * r + 1 ) - range( 2 * r ) );
                Kokkos::parallel_for(
                    Kokkos::TeamThreadRange( team, b, e ),
                    [&]( const Index k )
                    {
                        const double xk = xs( k, 0 ), yk = xs( k, 1 ), zk = xs( k, 2 ), rk = rs( k ), kd = double( k );
                        double ax[kLanes], ay[kLanes], az[kLanes], ph[kLanes];
                        for ( int u = 0; u < kLanes; ++u )
                            ax[u] = ay[u] = az[u] = ph[u] = 0.0;
                        // Cells, kLanes at a time, then the rest in lane 0.
                        const Index nc_main = nc - nc % kLanes;
                        for ( Index c = 0; c < nc_main; c += kLanes )
                            for ( int u = 0; u < kLanes; ++u )
                                cellTerm( cell, c + u, kCells, G, xk, yk, zk, ax[u], ay[u], az[u], ph[u] );
                        for ( Index c = nc_main; c < nc; ++c )
                            cellTerm( cell, c, kCells, G, xk, yk, zk, ax[0], ay[0], az[0], ph[0] );
                        const Index np_main = np - np % kLanes;
                        for ( Index j = 0; j < np_main; j += kLanes )
                            for ( int u = 0; u < kLanes; ++u )
                            {
                                const Index q = j + u;
                                softenedPairTerm( part( q ) - xk, part( kParts + q ) - yk, part( 2 * kParts + q ) - zk,
                                                  part( 3 * kParts + q ) < rk ? part( 3 * kParts + q ) : rk,
                                                  part( 4 * kParts + q ), part( 5 * kParts + q ) == kd, ax[u], ay[u],
                                                  az[u], ph[u] );
                            }
                        for ( Index q = np_main; q < np; ++q )
                            softenedPairTerm( part( q ) - xk, part( kParts + q ) - yk, part( 2 * kParts + q ) - zk,
                                              part( 3 * kParts + q ) < rk ? part( 3 * kParts + q ) : rk,
                                              part( 4 * kParts + q ), part( 5 * kParts + q ) == kd, ax[0], ay[0], az[0],
                                              ph[0] );
                        for ( Index r = 0; r < nr; ++r )
                            for ( Index j = range( 2 * r ); j < range( 2 * r + 1 ); ++j )
                                softenedPairTerm( xs( j, 0 ) - xk, xs( j, 1 ) - yk, xs( j, 2 ) - zk,
                                                  rs( j ) < rk ? rs( j ) : rk, G * ms( j ), j == k, ax[0], ay[0], az[0],
                                                  ph[0] );
                        double sx = 0, sy = 0, sz = 0, sp = 0;
                        for ( int u = 0; u < kLanes; ++u )
                        {
                            sx += ax[u];
                            sy += ay[u];
                            sz += az[u];
                            sp += ph[u];
                        }
                        acc_s( k, 0 ) += sx;
                        acc_s( k, 1 ) += sy;
                        acc_s( k, 2 ) += sz;
                        phi_s( k ) += sp;
                    } );
                Kokkos::single( Kokkos::PerTeam( team ), [&]() { count += double( e - b ) * partners; } );
                team.team_barrier();
                if ( top == 0 )
                    break;
            }
        },
        interactions );
    _stats.interactions = interactions;
    auto order = _order;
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
