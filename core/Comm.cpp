#include "Comm.hpp"

#include <cstdlib>
#include <stdexcept>

#ifdef RUBBLE_HAVE_MPI
#include <mpi.h>
#endif

namespace rubble
{
Comm& Comm::world()
{
    static Comm comm;
    return comm;
}

bool Comm::launchedByMpi()
{
    for ( const char* v : { "OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK", "MPI_LOCALNRANKS" } )
        if ( std::getenv( v ) != nullptr )
            return true;
    return false;
}

void Comm::initialise( int* argc, char*** argv )
{
#ifdef RUBBLE_HAVE_MPI
    if ( !launchedByMpi() )
        return; // a plain start: one rank, no MPI_Init (no singleton start-up)
    int started = 0;
    MPI_Initialized( &started );
    if ( !started )
        MPI_Init( argc, argv );
    Comm& w = world();
    MPI_Comm_rank( MPI_COMM_WORLD, &w._rank );
    MPI_Comm_size( MPI_COMM_WORLD, &w._size );
#else
    (void)argc;
    (void)argv;
#endif
}

void Comm::finalise()
{
#ifdef RUBBLE_HAVE_MPI
    int started = 0, ended = 0;
    MPI_Initialized( &started );
    MPI_Finalized( &ended );
    if ( started && !ended )
        MPI_Finalize();
#endif
}

void Comm::abortAll( int code )
{
#ifdef RUBBLE_HAVE_MPI
    if ( world().parallel() )
        MPI_Abort( MPI_COMM_WORLD, code );
#endif
    std::exit( code );
}

namespace
{
#ifdef RUBBLE_HAVE_MPI
template <class T>
MPI_Datatype mpiType();
template <>
MPI_Datatype mpiType<double>()
{
    return MPI_DOUBLE;
}
template <>
MPI_Datatype mpiType<std::uint64_t>()
{
    return MPI_UINT64_T;
}
#endif

#ifdef RUBBLE_HAVE_MPI
// MPI's int counts and displacements of a gather of counts[r] values from rank r, and the total.
std::size_t gatherLayout( const std::vector<std::size_t>& counts, std::vector<int>& icounts, std::vector<int>& displs )
{
    icounts.assign( counts.size(), 0 );
    displs.assign( counts.size(), 0 );
    std::size_t total = 0;
    for ( std::size_t r = 0; r < counts.size(); ++r )
    {
        if ( total + counts[r] > 2147483647ULL )
            throw std::runtime_error( "Comm::allgather: more than 2^31 values in one gather" );
        icounts[r] = static_cast<int>( counts[r] );
        displs[r] = static_cast<int>( total );
        total += counts[r];
    }
    return total;
}
#endif

template <class T>
std::vector<T> gatherAll( const Comm& c, const std::vector<T>& mine )
{
    if ( !c.parallel() )
        return mine;
#ifdef RUBBLE_HAVE_MPI
    unsigned long long count = mine.size();
    std::vector<unsigned long long> received( c.size() );
    MPI_Allgather( &count, 1, MPI_UNSIGNED_LONG_LONG, received.data(), 1, MPI_UNSIGNED_LONG_LONG, MPI_COMM_WORLD );
    std::vector<int> icounts, displs;
    std::vector<T> all( gatherLayout( std::vector<std::size_t>( received.begin(), received.end() ), icounts, displs ) );
    MPI_Allgatherv( mine.data(), icounts[c.rank()], mpiType<T>(), all.data(), icounts.data(), displs.data(),
                    mpiType<T>(), MPI_COMM_WORLD );
    return all;
#else
    return mine;
#endif
}
} // namespace

std::vector<double> Comm::allgather( const std::vector<double>& mine ) const { return gatherAll( *this, mine ); }

std::vector<std::vector<double>> Comm::alltoallv( const std::vector<std::vector<double>>& send ) const
{
    if ( static_cast<int>( send.size() ) != _size )
        throw std::logic_error( "Comm::alltoallv: " + std::to_string( send.size() ) + " send lists for " +
                                std::to_string( _size ) + " ranks" );
    std::vector<std::vector<double>> recv( _size );
    recv[_rank] = send[_rank];
    if ( !parallel() )
        return recv;
#ifdef RUBBLE_HAVE_MPI
    std::vector<unsigned long long> s64( _size, 0 ), r64( _size );
    for ( int r = 0; r < _size; ++r )
        if ( r != _rank )
            s64[r] = send[r].size();
    MPI_Alltoall( s64.data(), 1, MPI_UNSIGNED_LONG_LONG, r64.data(), 1, MPI_UNSIGNED_LONG_LONG, MPI_COMM_WORLD );
    std::vector<int> sc, sd, rc, rd;
    std::vector<double> out( gatherLayout( std::vector<std::size_t>( s64.begin(), s64.end() ), sc, sd ) ),
        in( gatherLayout( std::vector<std::size_t>( r64.begin(), r64.end() ), rc, rd ) );
    for ( int r = 0; r < _size; ++r )
        if ( r != _rank )
            std::copy( send[r].begin(), send[r].end(), out.begin() + sd[r] );
    MPI_Alltoallv( out.data(), sc.data(), sd.data(), MPI_DOUBLE, in.data(), rc.data(), rd.data(), MPI_DOUBLE,
                   MPI_COMM_WORLD );
    for ( int r = 0; r < _size; ++r )
        if ( r != _rank )
            recv[r].assign( in.begin() + rd[r], in.begin() + rd[r] + rc[r] );
#endif
    return recv;
}

std::vector<std::uint64_t> Comm::allgather( const std::vector<std::uint64_t>& mine ) const
{
    return gatherAll( *this, mine );
}

void Comm::allgatherInPlace( double* out, const std::vector<std::size_t>& offset ) const
{
    if ( !parallel() )
        return;
#ifdef RUBBLE_HAVE_MPI
    std::vector<int> counts( _size ), displs( _size );
    for ( int r = 0; r < _size; ++r )
    {
        if ( offset[r + 1] > 2147483647ULL )
            throw std::runtime_error( "Comm::allgatherInPlace: more than 2^31 values in one gather" );
        displs[r] = static_cast<int>( offset[r] );
        counts[r] = static_cast<int>( offset[r + 1] - offset[r] );
    }
    MPI_Allgatherv( MPI_IN_PLACE, 0, MPI_DATATYPE_NULL, out, counts.data(), displs.data(), MPI_DOUBLE, MPI_COMM_WORLD );
#else
    (void)out;
    (void)offset;
#endif
}

void Comm::allgather( const std::vector<double>& mine, const std::vector<std::size_t>& counts,
                      std::vector<double>& all ) const
{
    if ( !parallel() )
    {
        all = mine;
        return;
    }
#ifdef RUBBLE_HAVE_MPI
    std::vector<int> icounts, displs;
    const std::size_t total = gatherLayout( counts, icounts, displs );
    if ( mine.size() != counts[_rank] )
        throw std::logic_error( "Comm::allgather: this rank has " + std::to_string( mine.size() ) + " values, " +
                                std::to_string( counts[_rank] ) + " announced" );
    all.resize( total );
    MPI_Allgatherv( mine.data(), icounts[_rank], MPI_DOUBLE, all.data(), icounts.data(), displs.data(), MPI_DOUBLE,
                    MPI_COMM_WORLD );
#else
    (void)counts;
#endif
}

void Comm::anyOf( bool* flags, int n ) const
{
#ifdef RUBBLE_HAVE_MPI
    if ( parallel() )
    {
        std::vector<int> in( n ), out( n );
        for ( int k = 0; k < n; ++k )
            in[k] = flags[k] ? 1 : 0;
        MPI_Allreduce( in.data(), out.data(), n, MPI_INT, MPI_MAX, MPI_COMM_WORLD );
        for ( int k = 0; k < n; ++k )
            flags[k] = out[k] != 0;
    }
#else
    (void)flags;
    (void)n;
#endif
}

void Comm::barrier() const
{
#ifdef RUBBLE_HAVE_MPI
    if ( parallel() )
        MPI_Barrier( MPI_COMM_WORLD );
#endif
}

} // namespace rubble
