#include "RankMigration.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>

namespace rubble
{
std::vector<double> sortedRows( const std::vector<double>& flat, int w, int first_key, int keys )
{
    const std::size_t n = flat.size() / static_cast<std::size_t>( w );
    std::vector<std::size_t> order( n );
    std::iota( order.begin(), order.end(), std::size_t( 0 ) );
    std::sort( order.begin(), order.end(),
               [&]( std::size_t a, std::size_t b )
               {
                   for ( int k = 0; k < keys; ++k )
                   {
                       const double x = flat[a * w + first_key + k], y = flat[b * w + first_key + k];
                       if ( x != y )
                           return x < y;
                   }
                   return false;
               } );
    std::vector<double> out;
    out.reserve( flat.size() );
    for ( const std::size_t r : order )
        out.insert( out.end(), flat.begin() + r * w, flat.begin() + ( r + 1 ) * w );
    return out;
}

std::vector<double> migrateParticles( const Comm& comm, const std::vector<double>& particles, int width, int key_column,
                                      const std::vector<int>& new_rank )
{
    const std::size_t n = particles.size() / static_cast<std::size_t>( width );
    if ( new_rank.size() != n )
        throw std::logic_error( "migrateParticles: " + std::to_string( new_rank.size() ) + " ranks for " +
                                std::to_string( n ) + " particles" );
    std::vector<std::vector<double>> rows_to( comm.size() );
    for ( std::size_t i = 0; i < n; ++i )
    {
        if ( new_rank[i] < 0 || new_rank[i] >= comm.size() )
            throw std::logic_error( "migrateParticles: rank " + std::to_string( new_rank[i] ) + " of " +
                                    std::to_string( comm.size() ) );
        rows_to[new_rank[i]].insert( rows_to[new_rank[i]].end(), particles.begin() + i * width,
                                     particles.begin() + ( i + 1 ) * width );
    }
    std::vector<double> out;
    for ( const auto& in : comm.alltoallv( rows_to ) )
        out.insert( out.end(), in.begin(), in.end() );
    // A fixed order whatever the ranks were.
    return sortedRows( out, width, key_column, 1 );
}

std::vector<double> routeSprings( const Comm& comm, const std::vector<double>& springs, int width, int keys,
                                  const std::vector<int>& id_columns, const std::function<int( double )>& rank_of_id )
{
    std::vector<std::vector<double>> to( comm.size() );
    const std::size_t n = springs.size() / static_cast<std::size_t>( width );
    std::vector<int> sent; // the ranks this row went to
    for ( std::size_t k = 0; k < n; ++k )
    {
        const double* row = &springs[k * width];
        sent.clear();
        for ( const int c : id_columns )
        {
            const int r = rank_of_id( row[c] );
            if ( r < 0 || r >= comm.size() )
                throw std::logic_error( "routeSprings: particle id " + std::to_string( row[c] ) + " has rank " +
                                        std::to_string( r ) + " of " + std::to_string( comm.size() ) );
            if ( std::find( sent.begin(), sent.end(), r ) != sent.end() )
                continue;
            to[r].insert( to[r].end(), row, row + width );
            sent.push_back( r );
        }
    }
    std::vector<double> in;
    for ( const auto& part : comm.alltoallv( to ) )
        in.insert( in.end(), part.begin(), part.end() );
    in = sortedRows( in, width, 0, keys );
    // Each key once (a pair across two ranks arrives from both, the same bits).
    std::vector<double> out;
    out.reserve( in.size() );
    for ( std::size_t k = 0; k < in.size() / static_cast<std::size_t>( width ); ++k )
        if ( k == 0 || !std::equal( &in[k * width], &in[k * width] + keys, &in[( k - 1 ) * width] ) )
            out.insert( out.end(), in.begin() + k * width, in.begin() + ( k + 1 ) * width );
    return out;
}
} // namespace rubble
