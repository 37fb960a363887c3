#pragma once
// Which particles a rank must receive as ghosts for its contacts when ranks own only their own
// particles (issue 17, item 2: the halo of a domain decomposition; docs/parallel.md, "Towards owned
// particles with halos"). A building block: today's runs replicate the state on every rank and do
// not use it yet (test_rank_halo, and test_rank_halo_mpi on 2 and 3 ranks of real mpirun).
//
// A rank describes the region of its particles by boxes: its particles in Morton order, cut into
// blocks of `per_box` consecutive ones, each block's tight bounding box and largest radius. The
// boxes (56 bytes per 16 particles by default) are what the ranks exchange. Particle j of another rank can
// touch particle i of this rank within the neighbour skin only if |x_j - x_i| <= r_j + r_i + skin,
// hence only if x_j lies within r_j + r_max(box) + skin of the box that holds x_i: sending every j
// that passes this test for some box of rank r gives rank r every contact candidate of its own
// particles (a superset: on a dense polydisperse lattice 2.6 times the particles that have a
// candidate there at 16 per box, 2.1 at 4; test_rank_halo), each test one distance per box near it.
#include "core/Comm.hpp"
#include "core/Types.hpp"

#include <vector>

namespace rubble
{
struct HaloBox
{
    double lo[3], hi[3];
    double r_max = 0; // the largest radius of the box's particles
};

// The boxes of the particles `mine` (indices into x: 3 per particle, and radius), per_box >= 1.
std::vector<HaloBox> rankRegionBoxes( const std::vector<Index>& mine, const double* x, const double* radius,
                                      int per_box = 16 );

// For every rank r (boxes_of[r], r != me): which of my particles `mine` rank r needs as ghosts, within
// the neighbour skin (m): sends[r] ascending; sends[me] is empty.
std::vector<std::vector<Index>> haloSendLists( int me, const std::vector<std::vector<HaloBox>>& boxes_of,
                                               const std::vector<Index>& mine, const double* x, const double* radius,
                                               double skin );

// The halo exchange (collective over comm): every rank passes the rows of its own particles (`width`
// doubles each: x, y, z, radius first, then whatever else the contacts read); plan() returns the rows
// of the other ranks' particles that its particles may touch within the skin (rank by rank, each
// rank's in ascending row order): the ranks exchange their boxes (one all-gather), then each sends
// its part of every other rank's halo (one all-to-all). The plan is kept between neighbour-list
// rebuilds: refresh() sends the current rows of the same particles, in the same order, to the same
// ranks (one all-to-all, no boxes), as the ghosts' positions and velocities change every step.
class HaloExchange
{
  public:
    std::vector<double> plan( const Comm& comm, const std::vector<double>& rows, int width, double skin,
                              int per_box = 16 );
    std::vector<double> refresh( const Comm& comm, const std::vector<double>& rows ) const;
    // The same with pack(i, row) writing row i's `width` doubles: only the rows that are sent are made.
    template <class Pack>
    std::vector<double> refreshRows( const Comm& comm, Pack&& pack ) const
    {
        std::vector<std::vector<double>> out( comm.size() );
        for ( int r = 0; r < comm.size() && r < static_cast<int>( _sends.size() ); ++r )
        {
            out[r].resize( _sends[r].size() * _width );
            for ( std::size_t k = 0; k < _sends[r].size(); ++k )
                pack( _sends[r][k], &out[r][k * _width] );
        }
        const auto in = comm.alltoallv( out );
        std::vector<double> ghosts;
        for ( int r = 0; r < comm.size(); ++r )
            if ( r != comm.rank() )
                ghosts.insert( ghosts.end(), in[r].begin(), in[r].end() );
        return ghosts;
    }
    const std::vector<std::vector<Index>>& sends() const { return _sends; }

  private:
    int _width = 0;
    std::vector<std::vector<Index>> _sends;
};
} // namespace rubble
