#include "CellList.hpp"

#include "Backends.hpp"

#include "core/DeviceAlgorithms.hpp"

#include <stdexcept>
#include <string>

namespace rubble
{
template <class ExecSpace>
void CellList<ExecSpace>::build( const ExecSpace& space, const ParticleState<MemSpace>& p, double skin_m )
{
    const Index n_all = p.size();
    auto r = p.radius;
    double lo_r = 0, hi_r = 0;
    Kokkos::parallel_reduce(
        "rubble::ContactSolver::radii", Kokkos::RangePolicy<ExecSpace>( space, 0, n_all ),
        KOKKOS_LAMBDA( const Index i, double& lo, double& hi ) {
            if ( r( i ) < lo )
                lo = r( i );
            if ( r( i ) > hi )
                hi = r( i );
        },
        Kokkos::Min<double>( lo_r ), Kokkos::Max<double>( hi_r ) );
    if ( n_all == 0 )
        lo_r = hi_r = 1.0;
    if ( !( lo_r > 0.0 ) )
        throw std::runtime_error( "rubble: contact detection needs positive radii (smallest radius " +
                                  std::to_string( lo_r ) + " m)" );
    r_min = lo_r;
    skin = skin_m > 0 ? skin_m : 0.2 * r_min;
    cell = 2.0 * r_min + skin;
    // A level whose cells are no larger than the largest sphere's search half-width 2 r_max + skin.
    levels = 1;
    while ( levels < kCellLevels && edge( levels ) <= 2.0 * hi_r + skin )
        ++levels;
    std::size_t nb = 16;
    while ( nb < 2 * n_all )
        nb *= 2;
    buckets = nb;

    IndexView count( "rubble::ContactSolver::bucket_count", nb );
    auto x = p.x;
    for ( int l = levels; l < kCellLevels; ++l ) // (levels a previous build had and this one has not)
    {
        offset[l] = IndexView();
        particles[l] = IndexView();
    }
    for ( int l = 0; l < levels; ++l )
    {
        const CellHash h = hash( l );
        ensureSize( offset[l], nb + 1, "rubble::ContactSolver::bucket_offset" );
        ensureSize( particles[l], n_all, "rubble::ContactSolver::bucket_particles" );
        auto off = offset[l];
        auto parts = particles[l];
        if ( l > 0 )
            Kokkos::deep_copy( space, count, Index( 0 ) );
        Kokkos::parallel_for(
            "rubble::ContactSolver::cells::count", Kokkos::RangePolicy<ExecSpace>( space, 0, n_all ),
            KOKKOS_LAMBDA( const Index i ) { Kokkos::atomic_increment( &count( h.bucketOf( x, i ) ) ); } );
        exclusiveScan( space, count, off, nb );
        Kokkos::deep_copy( space, count, Index( 0 ) );
        Kokkos::parallel_for(
            "rubble::ContactSolver::cells::fill", Kokkos::RangePolicy<ExecSpace>( space, 0, n_all ),
            KOKKOS_LAMBDA( const Index i ) {
                const auto b = h.bucketOf( x, i );
                parts( off( b ) + Kokkos::atomic_fetch_add( &count( b ), Index( 1 ) ) ) = i;
            } );
        // Atomic fill order varies between runs: sort each bucket so that everything after is deterministic.
        Kokkos::parallel_for(
            "rubble::ContactSolver::cells::sort", Kokkos::RangePolicy<ExecSpace>( space, 0, nb ),
            KOKKOS_LAMBDA( const Index b ) {
                insertionSort( parts, off( b ), off( b + 1 ), []( Index u, Index w ) { return u < w; } );
            } );
    }
}

RUBBLE_INSTANTIATE_FOR_BACKENDS( CellList )
} // namespace rubble
