#pragma once
// The run's communicator (MPI_COMM_WORLD when rubble is built with MPI and started by mpirun; one
// rank otherwise): the few collectives a run needs, on host buffers. Every call is collective:
// every rank must make it, in the same order (docs/parallel.md).
//
// Built without MPI (RUBBLE_HAVE_MPI undefined) every call is the one-rank identity, so callers
// never need an #ifdef.
#include "Types.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace rubble
{
class Comm
{
  public:
    // The process's communicator: MPI_COMM_WORLD once initialise() has run, else one rank.
    static Comm& world();

    // MPI_Init (with argc/argv) when started by mpirun/srun (launchedByMpi), and MPI_Finalize; a
    // plain start stays one rank without initialising MPI.
    static void initialise( int* argc, char*** argv );
    static bool launchedByMpi();
    static void finalise();
    // Ends every rank (MPI_Abort) after an error on one: a rank that throws alone would otherwise
    // leave the others waiting in a collective for ever.
    [[noreturn]] static void abortAll( int code );

    int rank() const { return _rank; }
    int size() const { return _size; }
    bool parallel() const { return _size > 1; }
    bool writes() const { return _rank == 0; } // only rank 0 touches the run's files

    // Concatenation, in rank order, of every rank's `mine` (any lengths): the result on every rank.
    std::vector<double> allgather( const std::vector<double>& mine ) const;
    std::vector<std::uint64_t> allgather( const std::vector<std::uint64_t>& mine ) const;
    // The same with every rank's count known to all (counts[r] values from rank r): one collective,
    // into `all` (resized; a buffer kept by the caller is not allocated and faulted in again).
    void allgather( const std::vector<double>& mine, const std::vector<std::size_t>& counts,
                    std::vector<double>& all ) const;
    // Every rank's contribution to out, in place: rank r's values are out[offset[r], offset[r+1])
    // (offsets known to all ranks; out already holds this rank's own part).
    void allgatherInPlace( double* out, const std::vector<std::size_t>& offset ) const;

    // Point to point between all ranks: send[r] goes to rank r (send.size() == size(); send[rank()]
    // is returned as it is); returns recv, recv[r] what rank r sent to this one. One MPI_Alltoall of
    // the counts and one MPI_Alltoallv of the values (the halo exchange of RankHalo.hpp).
    std::vector<std::vector<double>> alltoallv( const std::vector<std::vector<double>>& send ) const;

    // Several flags in one reduction: flags[k] = whether any rank's flags[k] is set.
    void anyOf( bool* flags, int n ) const;
    void barrier() const;

    // Every rank's rows on every rank: rows_of[r] lists rank r's rows (the same lists on all ranks);
    // pack(i, row) writes this rank's row i (width doubles), unpack(i, row) stores another rank's.
    template <class Pack, class Unpack>
    void exchangeRows( const std::vector<std::vector<Index>>& rows_of, int width, Pack&& pack, Unpack&& unpack ) const
    {
        exchangeRows( rows_of, width, pack, unpack, {}, nullptr );
    }
    // ... and `tail` (the same length on every rank) after this rank's rows; tails gets every rank's.
    template <class Pack, class Unpack>
    void exchangeRows( const std::vector<std::vector<Index>>& rows_of, int width, Pack&& pack, Unpack&& unpack,
                       const std::vector<double>& tail, std::vector<double>* tails ) const
    {
        // (The buffers are kept between calls: a run exchanges the same sizes every step, and fresh
        // megabyte buffers cost page faults that made one rank wait for the other, 4 ms a step at 20k.)
        const auto& own = rows_of[_rank];
        std::vector<double>& mine = _send;
        mine.resize( own.size() * width + tail.size() );
        for ( std::size_t k = 0; k < own.size(); ++k )
            pack( own[k], &mine[k * width] );
        std::copy( tail.begin(), tail.end(), mine.begin() + own.size() * width );
        std::vector<std::size_t> counts( _size );
        for ( int r = 0; r < _size; ++r )
            counts[r] = rows_of[r].size() * width + tail.size();
        std::vector<double>& all = _receive;
        allgather( mine, counts, all );
        std::size_t at = 0;
        if ( tails )
            tails->clear();
        for ( int r = 0; r < _size; ++r )
        {
            for ( const Index i : rows_of[r] )
            {
                if ( r != _rank )
                    unpack( i, &all[at] );
                at += width;
            }
            if ( tails )
                tails->insert( tails->end(), all.begin() + at, all.begin() + at + tail.size() );
            at += tail.size();
        }
    }

  private:
    int _rank = 0, _size = 1;
    mutable std::vector<double> _send, _receive; // exchangeRows's buffers
};
} // namespace rubble
