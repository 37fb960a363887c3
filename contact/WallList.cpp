#include "WallList.hpp"

#include "Backends.hpp"

#include "core/DeviceAlgorithms.hpp"

namespace rubble
{
template <class ExecSpace>
WallList<ExecSpace>::WallList() : offset( "rubble::ContactSolver::wall_offset", 1 )
{
}

template <class ExecSpace>
void WallList<ExecSpace>::build( const ExecSpace& space, const ParticleState<MemSpace>& p,
                                 const Kokkos::View<Wall*, MemSpace>& walls, double skin, double t )
{
    const Index n = p.numOwned();
    const int n_walls = static_cast<int>( walls.extent( 0 ) );
    auto x = p.x;
    auto r = p.radius;
    auto id = p.id;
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
    ensureSize( offset, n + 1, "rubble::ContactSolver::wall_offset" );
    const Index m = exclusiveScan( space, count, offset, n );
    ensureSize( wall, m, "rubble::ContactSolver::wslot_wall" );
    slots.resize( m );
    ensureSize( out, m, "rubble::ContactSolver::wall_result" );
    ensureSize( key, m, "rubble::ContactSolver::wall_key" );
    auto off = offset;
    auto ww = wall;
    auto wk = key;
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

RUBBLE_INSTANTIATE_FOR_BACKENDS( WallList )
} // namespace rubble
