#include "NeighbourList.hpp"

#include "Backends.hpp"

#include "core/DeviceAlgorithms.hpp"

#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace rubble
{
namespace
{
// Visits the candidate partners j of owner i: r_j <= r_i (ties: larger id), |x_j - x_i| < r_i + r_j + skin,
// from the coarsest level of cells no larger than the owner's search half-width 2 r_i + skin (so a
// boulder visits ~5^3 cells of its size, not thousands of the smallest spheres' cells).
template <class MemSpace>
struct PairSearch
{
    Kokkos::View<double* [3], MemSpace> x;
    Kokkos::View<double*, MemSpace> r;
    Kokkos::View<ParticleId*, MemSpace> id;
    Kokkos::View<Index*, MemSpace> bucket_offset[kCellLevels], bucket_particles[kCellLevels];
    CellHash hashes[kCellLevels];
    double edges[kCellLevels];
    int levels;
    double skin;

    template <class ExecSpace>
    PairSearch( const ParticleState<MemSpace>& p, const CellList<ExecSpace>& cells )
        : x( p.x ), r( p.radius ), id( p.id ), levels( cells.levels ), skin( cells.skin )
    {
        for ( int l = 0; l < kCellLevels; ++l )
        {
            bucket_offset[l] = cells.offset[l];
            bucket_particles[l] = cells.particles[l];
            hashes[l] = cells.hash( l );
            edges[l] = cells.edge( l );
        }
    }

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
        int level = 0;
        while ( level + 1 < levels && edges[level + 1] <= reach )
            ++level;
        const CellHash& hash = hashes[level];
        const auto& offsets = bucket_offset[level];
        const auto& members = bucket_particles[level];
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
                    for ( Index k = offsets( b ); k < offsets( b + 1 ); ++k )
                    {
                        const Index j = members( k );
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
} // namespace

template <class ExecSpace>
PairList<ExecSpace>::PairList()
    : own_offset( "rubble::ContactSolver::own_offset", 1 ), rev_offset( "rubble::ContactSolver::rev_offset", 1 )
{
}

template <class ExecSpace>
void PairList<ExecSpace>::build( const ExecSpace& space, const ParticleState<MemSpace>& p,
                                 const CellList<ExecSpace>& cells, const Kokkos::View<std::uint8_t*, MemSpace>& mine )
{
    const Index n = p.numOwned();
    constexpr Index kMaxIndex = std::numeric_limits<SlotIndex>::max();
    if ( p.size() > kMaxIndex )
        throw std::runtime_error( "rubble: " + std::to_string( p.size() ) +
                                  " particles on one rank; the contact lists index at most " +
                                  std::to_string( kMaxIndex ) + " (run on more MPI ranks)" );
    const PairSearch<MemSpace> search( p, cells );
    releaseRows(); // (the scatter's rows follow the slots)
    const bool all = mine.extent( 0 ) == 0;
    // (A pair with neither particle this rank's gets no slot here; every particle: all.)
    // count -> scan -> fill
    IndexView count( "rubble::ContactSolver::pair_count", n + 1 );
    Kokkos::parallel_for(
        "rubble::ContactSolver::pairs::count", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index i ) {
            Index c = 0;
            search.forEach( i,
                            [&]( Index j )
                            {
                                if ( all || mine( i ) || mine( j ) )
                                    ++c;
                            } );
            count( i ) = c;
        } );
    ensureSize( own_offset, n + 1, "rubble::ContactSolver::own_offset" );
    const Index m = exclusiveScan( space, count, own_offset, n );
    if ( m > kMaxIndex )
        throw std::runtime_error(
            "rubble: " + std::to_string( m ) + " candidate pairs on one rank; the contact lists index at most " +
            std::to_string( kMaxIndex ) + " (run on more MPI ranks, or a smaller contact.skin_m)" );
    ensureSize( slot_j, m, "rubble::ContactSolver::slot_j" );
    slots.resize( m );
    n_owners = n;
    auto own = own_offset;
    auto sj = slot_j;
    built_id = p.id;
    auto id = p.id;
    Kokkos::parallel_for(
        "rubble::ContactSolver::pairs::fill", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index i ) {
            Index s = own( i );
            search.forEach( i,
                            [&]( Index j )
                            {
                                if ( !( all || mine( i ) || mine( j ) ) )
                                    return;
                                sj( s ) = static_cast<SlotIndex>( j );
                                ++s;
                            } );
            // Canonical order (by partner id): the force sums then do not depend on when or from
            // which positions the list was built (restart = no restart, bitwise).
            insertionSort( sj, own( i ), own( i + 1 ), [&]( Index u, Index w ) { return id( u ) < id( w ); } );
        } );

    // Reverse CSR: for each owned partner j, the slots where it is j (sorted by owner id).
    Kokkos::deep_copy( space, count, Index( 0 ) );
    Kokkos::parallel_for(
        "rubble::ContactSolver::reverse::count", Kokkos::RangePolicy<ExecSpace>( space, 0, m ),
        KOKKOS_LAMBDA( const Index s ) {
            if ( sj( s ) < n )
                Kokkos::atomic_increment( &count( sj( s ) ) );
        } );
    ensureSize( rev_offset, n + 1, "rubble::ContactSolver::rev_offset" );
    const Index m_rev = exclusiveScan( space, count, rev_offset, n );
    ensureSize( rev_slots, m_rev, "rubble::ContactSolver::rev_slots" );
    auto rev = rev_offset;
    auto rslots = rev_slots;
    Kokkos::deep_copy( space, count, Index( 0 ) );
    Kokkos::parallel_for(
        "rubble::ContactSolver::reverse::fill", Kokkos::RangePolicy<ExecSpace>( space, 0, m ),
        KOKKOS_LAMBDA( const Index s ) {
            const Index j = sj( s );
            if ( j < n )
                rslots( rev( j ) + Kokkos::atomic_fetch_add( &count( j ), Index( 1 ) ) ) = static_cast<SlotIndex>( s );
        } );
    Kokkos::parallel_for(
        "rubble::ContactSolver::reverse::sort", Kokkos::RangePolicy<ExecSpace>( space, 0, n ),
        KOKKOS_LAMBDA( const Index j ) {
            insertionSort( rslots, rev( j ), rev( j + 1 ),
                           [&]( Index u, Index w )
                           { return id( ownerOfSlot( own, n, u ) ) < id( ownerOfSlot( own, n, w ) ); } );
        } );
}

template <class ExecSpace>
void PairList<ExecSpace>::sizeShares( bool shares, bool scatter )
{
    if ( shares )
    {
        const bool allocated = partner.extent( 0 ) < slots.size; // (ensureSize keeps no contents)
        ensureSize( partner, slots.size, "rubble::ContactSolver::partner_share" );
        if ( allocated )
            Kokkos::deep_copy( partner, PartnerShare() );
    }
    else
        partner = Kokkos::View<PartnerShare*, MemSpace>();
    if ( !scatter )
    {
        ensureSize( owned, n_owners, "rubble::ContactSolver::owned_share" );
        releaseRows();
        return;
    }
    owned = Kokkos::View<OwnedShare*, MemSpace>(); // (the owners' sums go into their rows)
    if ( group_row.extent( 0 ) == 0 )
        buildScatterRows();
}

template <class ExecSpace>
void PairList<ExecSpace>::buildScatterRows()
{
    if constexpr ( !std::is_same<MemSpace, Kokkos::HostSpace>::value )
        throw std::logic_error( "rubble::PairList::buildScatterRows: the scatter's rows are host memory only" );
    else
    {
        // The groups in order, each its owners' rows, then a row for each outside partner at its
        // first slot (slot order): O(slots), once per build.
        const Index n = n_owners, m = slots.size;
        if ( !groups.cover( n ) )
            groups = ScatterGroups::balanced( own_offset, n );
        slot_row = Kokkos::View<std::uint32_t*, MemSpace>(
            Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::ContactSolver::slot_row" ), m );
        IndexView first_row( "rubble::ContactSolver::group_row", kScatterGroups + 1 ); // (group_row: at the end)
        std::vector<int> stamp( n, -1 );
        std::vector<std::uint32_t> row_of( n );
        std::vector<std::pair<Index, std::uint32_t>> extras; // (particle, row), by group
        Index rows = 0;
        for ( int g = 0; g < kScatterGroups; ++g )
        {
            const Index i0 = groups.start[g], i1 = groups.start[g + 1];
            first_row( g ) = rows;
            rows += i1 - i0;
            for ( Index s = own_offset( i0 ); s < own_offset( i1 ); ++s )
            {
                const Index j = slot_j( s );
                if ( j >= n )
                    throw std::logic_error( "rubble::PairList::buildScatterRows: a partner beyond the owners (ghosts "
                                            "need the gather)" );
                if ( j >= i0 && j < i1 )
                {
                    slot_row( s ) = static_cast<std::uint32_t>( first_row( g ) + ( j - i0 ) );
                    continue;
                }
                if ( stamp[j] != g )
                {
                    stamp[j] = g;
                    row_of[j] = static_cast<std::uint32_t>( rows++ );
                    extras.emplace_back( j, row_of[j] );
                }
                slot_row( s ) = row_of[j];
            }
        }
        first_row( kScatterGroups ) = rows;
        if ( rows > Index( std::numeric_limits<std::uint32_t>::max() ) )
            throw std::runtime_error( "rubble: too many scatter rows on one rank; use contact.force_sum = \"gather\"" );
        extra_offset = IndexView( "rubble::ContactSolver::extra_offset", n + 1 );
        for ( const auto& e : extras )
            ++extra_offset( e.first + 1 );
        for ( Index k = 0; k < n; ++k )
            extra_offset( k + 1 ) += extra_offset( k );
        extra_row = Kokkos::View<std::uint32_t*, MemSpace>(
            Kokkos::view_alloc( Kokkos::WithoutInitializing, "rubble::ContactSolver::extra_row" ), extras.size() );
        std::vector<Index> fill( n, 0 );
        for ( const auto& e : extras ) // (ascending groups, so each particle's rows ascend)
            extra_row( extra_offset( e.first ) + fill[e.first]++ ) = e.second;
        received = Kokkos::View<double* [8], MemSpace>(); // (freed before its replacement)
        received = Kokkos::View<double* [8], MemSpace>( "rubble::ContactSolver::received", rows );
        group_row = first_row;
    }
}

RUBBLE_INSTANTIATE_FOR_BACKENDS( PairList )
} // namespace rubble
