#include "VoronoiCells.hpp"

#include "MeshDistance.hpp"

#include "core/Units.hpp"

#include <Kokkos_Core.hpp>
#include <voro++/voro++.hh>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <type_traits>

namespace rubble
{
namespace
{
// A Voro++ wall: the tangent plane of the boundary at the point nearest to the particle, from
// depths and normals computed once per pass (the loop names the particle before each cell).
// Cells of particles deeper than `reach` cannot meet the boundary and are not cut.
class BoundaryWall : public voro::wall
{
  public:
    BoundaryWall( const std::vector<double>& depth, const std::vector<Vec3>& normal, double reach )
        : _depth( depth ), _normal( normal ), _reach( reach )
    {
    }
    void setParticle( int id ) { _id = id; }
    bool point_inside( double, double, double ) override { return _depth[_id] > 0; }
    bool cut_cell( voro::voronoicell& c, double, double, double ) override { return cut( c ); }
    bool cut_cell( voro::voronoicell_neighbor& c, double, double, double ) override { return cut( c ); }

  private:
    template <class Cell>
    bool cut( Cell& c )
    {
        const double d = _depth[_id];
        if ( d <= 0 )
            return false;
        if ( d > _reach )
            return true;
        const Vec3& n = _normal[_id];
        // Voro++ keeps the part of the cell with n.X < rsq / 2 (X relative to the particle).
        return c.plane( n.x, n.y, n.z, 2.0 * d );
    }
    const std::vector<double>& _depth;
    const std::vector<Vec3>& _normal;
    double _reach;
    int _id = 0;
};
} // namespace

VoronoiResult voronoiCells( const std::vector<Vec3>& x, const std::vector<double>& radius, const TriangleMesh* shape,
                            Tessellation kind )
{
    const auto t0 = std::chrono::steady_clock::now();
    const std::size_t n = x.size();
    VoronoiResult out;
    out.volume.assign( n, 0.0 );
    out.depth.assign( n, 0.0 );
    if ( n == 0 )
        return out;
    std::unique_ptr<MeshDistance> mesh;
    Vec3 lo( INFINITY, INFINITY, INFINITY ), hi( -INFINITY, -INFINITY, -INFINITY );
    double r_max = 0, sphere = 0;
    for ( std::size_t i = 0; i < n; ++i )
    {
        r_max = std::max( r_max, radius[i] );
        sphere = std::max( sphere, norm( x[i] ) + radius[i] );
        for ( int d = 0; d < 3; ++d )
        {
            lo[d] = std::min( lo[d], x[i][d] );
            hi[d] = std::max( hi[d], x[i][d] );
        }
    }
    if ( shape )
    {
        mesh = std::make_unique<MeshDistance>( *shape );
        for ( const auto& v : shape->vertices )
            for ( int d = 0; d < 3; ++d )
            {
                lo[d] = std::min( lo[d], v[d] );
                hi[d] = std::max( hi[d], v[d] );
            }
    }
    else
        for ( int d = 0; d < 3; ++d )
        {
            lo[d] = std::min( lo[d], -sphere );
            hi[d] = std::max( hi[d], sphere );
        }
    for ( int d = 0; d < 3; ++d )
    {
        lo[d] -= r_max;
        hi[d] += r_max;
    }
    // About 5 particles per block (Voro++'s advice).
    const Vec3 span = hi - lo;
    const double block = std::cbrt( span.x * span.y * span.z * 5.0 / double( n ) );
    const int nx = std::max( 1, int( span.x / block ) ), ny = std::max( 1, int( span.y / block ) ),
              nz = std::max( 1, int( span.z / block ) );
    // Depth below the boundary and its outward normal, per particle.
    std::vector<Vec3> normal( n );
    Kokkos::parallel_for( "rubble::voronoi_depth", Kokkos::RangePolicy<Kokkos::DefaultHostExecutionSpace>( 0, n ),
                          [&]( std::size_t i )
                          {
                              if ( mesh )
                              {
                                  Vec3 q;
                                  out.depth[i] = -mesh->closestPoint( x[i], q, normal[i] );
                              }
                              else
                              {
                                  const double r = norm( x[i] );
                                  out.depth[i] = sphere - r;
                                  normal[i] = r > 0 ? ( 1.0 / r ) * x[i] : Vec3( 0, 0, 1 );
                              }
                          } );
    // A cell lies within a few particle spacings of its particle; deeper cells are not cut.
    const double reach = 8.0 * r_max;
    const int chunks = std::max( 1, Kokkos::DefaultHostExecutionSpace::concurrency() );
    // One chunk's cells in a container of every particle (voro::container or container_poly).
    auto cells = [&]( auto& con, int chunk )
    {
        BoundaryWall wall( out.depth, normal, reach );
        con.add_wall( wall );
        for ( std::size_t i = 0; i < n; ++i )
            if constexpr ( std::is_same_v<std::decay_t<decltype( con )>, voro::container_poly> )
                con.put( static_cast<int>( i ), x[i].x, x[i].y, x[i].z, radius[i] );
            else
                con.put( static_cast<int>( i ), x[i].x, x[i].y, x[i].z );
        voro::voronoicell cell;
        voro::c_loop_all loop( con );
        if ( loop.start() )
            do
            {
                const int id = loop.pid();
                if ( id % chunks != chunk )
                    continue;
                wall.setParticle( id );
                if ( con.compute_cell( cell, loop ) )
                    out.volume[id] = cell.volume();
            } while ( loop.inc() );
    };
    Kokkos::parallel_for(
        "rubble::voronoi_cells", Kokkos::RangePolicy<Kokkos::DefaultHostExecutionSpace>( 0, chunks ),
        [&]( int chunk )
        {
            if ( kind == Tessellation::radical )
            {
                voro::container_poly con( lo.x, hi.x, lo.y, hi.y, lo.z, hi.z, nx, ny, nz, false, false, false, 8 );
                cells( con, chunk );
            }
            else
            {
                voro::container con( lo.x, hi.x, lo.y, hi.y, lo.z, hi.z, nx, ny, nz, false, false, false, 8 );
                cells( con, chunk );
            }
        } );
    out.seconds = std::chrono::duration<double>( std::chrono::steady_clock::now() - t0 ).count();
    return out;
}

double localPackingFraction( double radius, double cell_volume )
{
    return cell_volume > 0 ? 4.0 / 3.0 * units::pi * std::pow( radius, 3 ) / cell_volume : 0.0;
}

double internalPackingFraction( const VoronoiResult& v, const std::vector<double>& radius, double min_depth,
                                std::size_t& count, const std::vector<std::uint8_t>& selected )
{
    double sum = 0;
    count = 0;
    for ( std::size_t i = 0; i < radius.size(); ++i )
    {
        if ( v.volume[i] <= 0 || v.depth[i] < min_depth || ( !selected.empty() && !selected[i] ) )
            continue;
        sum += localPackingFraction( radius[i], v.volume[i] );
        ++count;
    }
    return count ? sum / double( count ) : NAN;
}
} // namespace rubble
