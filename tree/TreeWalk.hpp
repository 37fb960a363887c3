#pragma once
// The Barnes-Hut walk of TreeGravity (SPEC "Gravity"), one team per walk group (a node of at most
// group_size particles). The team's lists live in scratch memory, as structure-of-arrays copies:
// accepted cells (com, mass, quadrupole: 10 doubles) and the particles of opened leaves (position,
// radius, G m, sorted index as a double: 6 values). The traversal (one thread, `gather`) fills them
// until one is full; then each particle of the group (the team's threads share them) sums both
// lists (`sumLists`) in kLanes independent partial sums, added in a fixed order at the end, so that
// the loops vectorise on CPUs without reordering anything non-deterministically; then the
// traversal goes on from its saved stack. A cell's data is read from the tree once per group.
// Leaves larger than kLeafCopy (coincident particles at the deepest level) go to a range list,
// summed directly. Included by TreeGravity.cpp only (its explicit instantiations and -march flags).
#include "GravityLaw.hpp"

#include "core/Types.hpp"

#include <Kokkos_Core.hpp>

#include <cstdint>

namespace rubble
{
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

template <class ExecSpace>
struct TreeWalkKernel
{
    using MemSpace = typename ExecSpace::memory_space;
    using Vec3View = Kokkos::View<double* [3], MemSpace>;
    using ScalarView = Kokkos::View<double*, MemSpace>;
    using IndexView = Kokkos::View<Index*, MemSpace>;
    using Policy = Kokkos::TeamPolicy<ExecSpace>;
    using Member = typename Policy::member_type;
    using Scratch = typename ExecSpace::scratch_memory_space;
    using ScratchD = Kokkos::View<double*, Scratch, Kokkos::MemoryTraits<Kokkos::Unmanaged>>;
    using ScratchI = Kokkos::View<Index*, Scratch, Kokkos::MemoryTraits<Kokkos::Unmanaged>>;

    static constexpr bool kHost = Kokkos::SpaceAccessibility<Kokkos::HostSpace, MemSpace>::accessible;
    // (~47 KB of lists per team on the host, ~24 KB on GPUs, within the 48 KB of shared memory.)
    static constexpr Index kCells = kHost ? 256 : 128, kParts = kHost ? 512 : 256, kLeafCopy = 64, kRanges = 32,
                           kStack = 256;
    static constexpr int kLanes = kHost ? 8 : 1;

    // The tree (node arrays, level by level) and the particles in Morton order.
    IndexView groups, begin, end, first_child, n_children;
    Kokkos::View<int*, MemSpace> level;
    ScalarView mass, delta;
    Vec3View com;
    Kokkos::View<double* [6], MemSpace> quad;
    Vec3View xs;
    ScalarView ms, rs;
    double side = 1.0, inv_theta = 2.0, G = 0.0;
    // Results, in sorted order (added to: start from zero).
    Vec3View acc_s;
    ScalarView phi_s;

    // One team's lists and the traversal's saved state.
    struct Lists
    {
        ScratchD cell, part;
        ScratchI range, stack, state; // state: stack top, cells, particles, ranges
    };

    static std::size_t scratchBytes()
    {
        return ScratchD::shmem_size( 10 * kCells ) + ScratchD::shmem_size( 6 * kParts ) +
               ScratchI::shmem_size( 2 * kRanges ) + ScratchI::shmem_size( kStack ) + ScratchI::shmem_size( 4 );
    }

    Policy policy( const ExecSpace& space ) const
    {
        Policy p( space, static_cast<int>( groups.extent( 0 ) ), kHost ? 1 : 32 );
        return p.set_scratch_size( 0, Kokkos::PerTeam( scratchBytes() ) );
    }

    KOKKOS_INLINE_FUNCTION void operator()( const Member& team, double& count ) const
    {
        const Index group = groups( team.league_rank() );
        const Index b = begin( group ), e = end( group );
        Lists l{ ScratchD( team.team_scratch( 0 ), 10 * kCells ), ScratchD( team.team_scratch( 0 ), 6 * kParts ),
                 ScratchI( team.team_scratch( 0 ), 2 * kRanges ), ScratchI( team.team_scratch( 0 ), kStack ),
                 ScratchI( team.team_scratch( 0 ), 4 ) };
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
                            l.stack( 0 ) = 0;
                            l.state( 0 ) = 1;
                        } );
        team.team_barrier();
        for ( ;; )
        {
            Kokkos::single( Kokkos::PerTeam( team ), [&]() { gather( l, lo, hi ); } );
            team.team_barrier();
            const Index top = l.state( 0 ), nc = l.state( 1 ), np = l.state( 2 ), nr = l.state( 3 );
            double partners = double( nc + np );
            for ( Index r = 0; r < nr; ++r )
                partners += double( l.range( 2 * r + 1 ) - l.range( 2 * r ) );
            Kokkos::parallel_for( Kokkos::TeamThreadRange( team, b, e ),
                                  [&]( const Index k ) { sumLists( l, k, nc, np, nr ); } );
            Kokkos::single( Kokkos::PerTeam( team ), [&]() { count += double( e - b ) * partners; } );
            team.team_barrier();
            if ( top == 0 )
                break;
        }
    }

    // The traversal from the saved stack, for the group's bounding box [lo, hi]: accepted cells to
    // l.cell, small opened leaves to l.part, large ones to l.range, until one list is full.
    KOKKOS_INLINE_FUNCTION void gather( const Lists& l, const Vec3& lo, const Vec3& hi ) const
    {
        Index top = l.state( 0 ), nc = 0, np = 0, nr = 0;
        while ( top > 0 )
        {
            const Index node = l.stack( --top );
            if ( mass( node ) == 0.0 )
                continue;
            const Vec3 c = load3( com, node );
            Vec3 gap;
            for ( int d = 0; d < 3; ++d )
                gap[d] = c[d] < lo[d] ? lo[d] - c[d] : ( c[d] > hi[d] ? c[d] - hi[d] : 0.0 );
            const double size = side / double( std::uint64_t( 1 ) << level( node ) );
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
                    l.cell( d * kCells + nc ) = c[d];
                l.cell( 3 * kCells + nc ) = mass( node );
                for ( int q = 0; q < 6; ++q )
                    l.cell( ( 4 + q ) * kCells + nc ) = quad( node, q );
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
                        l.part( d * kParts + np ) = xs( j, d );
                    l.part( 3 * kParts + np ) = rs( j );
                    l.part( 4 * kParts + np ) = G * ms( j );
                    l.part( 5 * kParts + np ) = double( j ); // (a double: compared in the vector loop)
                }
            }
            else if ( n_children( node ) == 0 )
            {
                if ( nr == kRanges )
                {
                    ++top;
                    break;
                }
                l.range( 2 * nr ) = begin( node );
                l.range( 2 * nr + 1 ) = end( node );
                ++nr;
            }
            else // children in reverse so that they are visited in Morton order
                for ( Index ch = first_child( node ) + n_children( node ); ch > first_child( node ); --ch )
                    if ( top < kStack )
                        l.stack( top++ ) = ch - 1;
        }
        l.state( 0 ) = top;
        l.state( 1 ) = nc;
        l.state( 2 ) = np;
        l.state( 3 ) = nr;
    }

    // Sorted particle k's pull from the lists (nc cells, np particles, nr ranges), added to acc_s, phi_s.
    KOKKOS_INLINE_FUNCTION void sumLists( const Lists& l, Index k, Index nc, Index np, Index nr ) const
    {
        const double xk = xs( k, 0 ), yk = xs( k, 1 ), zk = xs( k, 2 ), rk = rs( k ), kd = double( k );
        double ax[kLanes], ay[kLanes], az[kLanes], ph[kLanes];
        for ( int u = 0; u < kLanes; ++u )
            ax[u] = ay[u] = az[u] = ph[u] = 0.0;
        // Cells, kLanes at a time, then the rest in lane 0.
        const Index nc_main = nc - nc % kLanes;
        for ( Index c = 0; c < nc_main; c += kLanes )
            for ( int u = 0; u < kLanes; ++u )
                cellTerm( l.cell, c + u, kCells, G, xk, yk, zk, ax[u], ay[u], az[u], ph[u] );
        for ( Index c = nc_main; c < nc; ++c )
            cellTerm( l.cell, c, kCells, G, xk, yk, zk, ax[0], ay[0], az[0], ph[0] );
        const auto& part = l.part;
        const Index np_main = np - np % kLanes;
        for ( Index j = 0; j < np_main; j += kLanes )
            for ( int u = 0; u < kLanes; ++u )
            {
                const Index q = j + u;
                const double rq = part( 3 * kParts + q );
                softenedPairTerm( part( q ) - xk, part( kParts + q ) - yk, part( 2 * kParts + q ) - zk,
                                  rq < rk ? rq : rk, part( 4 * kParts + q ), part( 5 * kParts + q ) == kd, ax[u], ay[u],
                                  az[u], ph[u] );
            }
        for ( Index q = np_main; q < np; ++q )
            softenedPairTerm( part( q ) - xk, part( kParts + q ) - yk, part( 2 * kParts + q ) - zk,
                              part( 3 * kParts + q ) < rk ? part( 3 * kParts + q ) : rk, part( 4 * kParts + q ),
                              part( 5 * kParts + q ) == kd, ax[0], ay[0], az[0], ph[0] );
        for ( Index r = 0; r < nr; ++r )
            for ( Index j = l.range( 2 * r ); j < l.range( 2 * r + 1 ); ++j )
                softenedPairTerm( xs( j, 0 ) - xk, xs( j, 1 ) - yk, xs( j, 2 ) - zk, rs( j ) < rk ? rs( j ) : rk,
                                  G * ms( j ), j == k, ax[0], ay[0], az[0], ph[0] );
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
    }
};
} // namespace rubble
