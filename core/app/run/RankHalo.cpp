#include "RankHalo.hpp"

#include "core/Morton.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <unordered_map>

namespace rubble
{
std::vector<HaloBox> rankRegionBoxes( const std::vector<Index>& mine, const double* x, const double* radius,
                                      int per_box )
{
    const std::size_t n = mine.size(), block = static_cast<std::size_t>( std::max( per_box, 1 ) );
    const std::vector<std::uint64_t> code =
        mortonCodesInBoundingCube( n, [&]( std::size_t k, int d ) { return x[3 * mine[k] + d]; } );
    std::vector<std::size_t> order( n );
    std::iota( order.begin(), order.end(), std::size_t( 0 ) );
    std::sort( order.begin(), order.end(),
               [&]( std::size_t a, std::size_t b )
               { return code[a] != code[b] ? code[a] < code[b] : mine[a] < mine[b]; } );
    // Runs of `block` consecutive particles, and a new box wherever the Morton order jumps: when the
    // next particle would stretch the box beyond kSpan of its largest radii on a side (at an octant
    // boundary the next particle may be far; one stretched box would bring a whole region's halo).
    constexpr double kSpan = 8.0;
    std::vector<HaloBox> boxes;
    HaloBox b;
    std::size_t in_box = 0;
    auto start = [&]
    {
        b = HaloBox();
        for ( int d = 0; d < 3; ++d )
        {
            b.lo[d] = INFINITY;
            b.hi[d] = -INFINITY;
        }
        in_box = 0;
    };
    start();
    for ( std::size_t k = 0; k < n; ++k )
    {
        const Index i = mine[order[k]];
        if ( in_box > 0 )
        {
            const double r_max = std::max( b.r_max, radius[i] );
            double side = 0;
            for ( int d = 0; d < 3; ++d )
                side = std::max( side, std::max( b.hi[d], x[3 * i + d] ) - std::min( b.lo[d], x[3 * i + d] ) );
            if ( in_box == block || side > kSpan * r_max )
            {
                boxes.push_back( b );
                start();
            }
        }
        for ( int d = 0; d < 3; ++d )
        {
            b.lo[d] = std::min( b.lo[d], x[3 * i + d] );
            b.hi[d] = std::max( b.hi[d], x[3 * i + d] );
        }
        b.r_max = std::max( b.r_max, radius[i] );
        ++in_box;
    }
    if ( in_box > 0 )
        boxes.push_back( b );
    return boxes;
}

namespace
{
// The boxes of one rank in a uniform grid of cells of side h: each box, grown by its reach, is listed
// in every cell it overlaps, so a point finds every box within reach in its own cell.
class BoxGrid
{
  public:
    BoxGrid( const std::vector<HaloBox>& boxes, double r_sender_max, double skin ) : _boxes( boxes )
    {
        double extent = 0;
        for ( const auto& b : boxes )
            for ( int d = 0; d < 3; ++d )
                extent = std::max( extent, b.hi[d] - b.lo[d] + 2 * reach( b, r_sender_max, skin ) );
        _h = extent > 0 ? extent : 1.0;
        for ( std::size_t k = 0; k < boxes.size(); ++k )
        {
            const double g = reach( boxes[k], r_sender_max, skin );
            long lo[3], hi[3];
            for ( int d = 0; d < 3; ++d )
            {
                lo[d] = cell( boxes[k].lo[d] - g );
                hi[d] = cell( boxes[k].hi[d] + g );
            }
            for ( long a = lo[0]; a <= hi[0]; ++a )
                for ( long b = lo[1]; b <= hi[1]; ++b )
                    for ( long c = lo[2]; c <= hi[2]; ++c )
                        _cells[key( a, b, c )].push_back( k );
        }
    }

    // Whether the sphere of radius r at p lies within r + r_max + skin of one of the boxes.
    bool near( const double* p, double r, double skin ) const
    {
        const auto it = _cells.find( key( cell( p[0] ), cell( p[1] ), cell( p[2] ) ) );
        if ( it == _cells.end() )
            return false;
        for ( const std::size_t k : it->second )
        {
            const HaloBox& b = _boxes[k];
            double d2 = 0;
            for ( int d = 0; d < 3; ++d )
            {
                const double out = std::max( { b.lo[d] - p[d], 0.0, p[d] - b.hi[d] } );
                d2 += out * out;
            }
            const double reach_j = r + b.r_max + skin;
            if ( d2 <= reach_j * reach_j )
                return true;
        }
        return false;
    }

  private:
    static double reach( const HaloBox& b, double r_sender_max, double skin ) { return r_sender_max + b.r_max + skin; }
    long cell( double v ) const { return static_cast<long>( std::floor( v / _h ) ); }
    static std::uint64_t key( long a, long b, long c )
    {
        // 21 bits per axis (cells of the size of a box: ample for any body), two's complement wrapped.
        const std::uint64_t m = ( std::uint64_t( 1 ) << 21 ) - 1;
        return ( std::uint64_t( a ) & m ) | ( ( std::uint64_t( b ) & m ) << 21 ) | ( ( std::uint64_t( c ) & m ) << 42 );
    }
    const std::vector<HaloBox>& _boxes;
    double _h = 1;
    std::unordered_map<std::uint64_t, std::vector<std::size_t>> _cells;
};
} // namespace

std::vector<std::vector<Index>> haloSendLists( int me, const std::vector<std::vector<HaloBox>>& boxes_of,
                                               const std::vector<Index>& mine, const double* x, const double* radius,
                                               double skin )
{
    std::vector<std::vector<Index>> sends( boxes_of.size() );
    double r_mine = 0;
    for ( const Index i : mine )
        r_mine = std::max( r_mine, radius[i] );
    std::vector<Index> sorted = mine;
    std::sort( sorted.begin(), sorted.end() );
    for ( std::size_t r = 0; r < boxes_of.size(); ++r )
    {
        if ( static_cast<int>( r ) == me || boxes_of[r].empty() )
            continue;
        const BoxGrid grid( boxes_of[r], r_mine, skin );
        for ( const Index j : sorted )
            if ( grid.near( &x[3 * j], radius[j], skin ) )
                sends[r].push_back( j );
    }
    return sends;
}

std::vector<double> HaloExchange::plan( const Comm& comm, const std::vector<double>& rows, int width, double skin,
                                        int per_box )
{
    _width = width;
    const std::size_t n = rows.size() / static_cast<std::size_t>( width );
    std::vector<double> x( 3 * n ), radius( n );
    std::vector<Index> mine( n );
    for ( std::size_t i = 0; i < n; ++i )
    {
        for ( int d = 0; d < 3; ++d )
            x[3 * i + d] = rows[i * width + d];
        radius[i] = rows[i * width + 3];
        mine[i] = i;
    }
    // Every rank's boxes, 7 values each, and how many each rank has.
    constexpr int kBox = 7;
    const std::vector<HaloBox> own = rankRegionBoxes( mine, x.data(), radius.data(), per_box );
    std::vector<double> flat;
    for ( const auto& b : own )
        flat.insert( flat.end(), { b.lo[0], b.lo[1], b.lo[2], b.hi[0], b.hi[1], b.hi[2], b.r_max } );
    const std::vector<std::uint64_t> counts = comm.allgather( std::vector<std::uint64_t>{ own.size() } );
    std::vector<std::size_t> values( comm.size() );
    for ( int r = 0; r < comm.size(); ++r )
        values[r] = counts[r] * kBox;
    std::vector<double> all;
    comm.allgather( flat, values, all ); // (the counts are known: no second exchange of them)
    std::vector<std::vector<HaloBox>> boxes_of( comm.size() );
    std::size_t at = 0;
    for ( int r = 0; r < comm.size(); ++r )
        for ( std::uint64_t k = 0; k < counts[r]; ++k, at += kBox )
        {
            HaloBox b;
            for ( int d = 0; d < 3; ++d )
            {
                b.lo[d] = all[at + d];
                b.hi[d] = all[at + 3 + d];
            }
            b.r_max = all[at + 6];
            boxes_of[r].push_back( b );
        }
    _sends = haloSendLists( comm.rank(), boxes_of, mine, x.data(), radius.data(), skin );
    return refresh( comm, rows );
}

std::vector<double> HaloExchange::refresh( const Comm& comm, const std::vector<double>& rows ) const
{
    return refreshRows( comm, [&]( Index i, double* row )
                        { std::copy( rows.begin() + i * _width, rows.begin() + ( i + 1 ) * _width, row ); } );
}
} // namespace rubble
