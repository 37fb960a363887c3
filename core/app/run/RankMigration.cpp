#include "RankMigration.hpp"

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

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

RankRows migrateParticles( const Comm& comm, const std::vector<double>& particles, int width, int id_column,
                           const std::vector<int>& new_rank, const std::vector<double>& history, int history_width )
{
    const std::size_t n = particles.size() / static_cast<std::size_t>( width );
    if ( new_rank.size() != n )
        throw std::logic_error( "migrateParticles: " + std::to_string( new_rank.size() ) + " ranks for " +
                                std::to_string( n ) + " particles" );
    // Where each of this rank's particles goes, by id (ids are exact in a double below 2^53).
    std::unordered_map<double, int> rank_of_id;
    for ( std::size_t i = 0; i < n; ++i )
    {
        if ( new_rank[i] < 0 || new_rank[i] >= comm.size() )
            throw std::logic_error( "migrateParticles: rank " + std::to_string( new_rank[i] ) + " of " +
                                    std::to_string( comm.size() ) );
        rank_of_id[particles[i * width + id_column]] = new_rank[i];
    }
    std::vector<std::vector<double>> rows_to( comm.size() ), history_to( comm.size() );
    for ( std::size_t i = 0; i < n; ++i )
        rows_to[new_rank[i]].insert( rows_to[new_rank[i]].end(), particles.begin() + i * width,
                                     particles.begin() + ( i + 1 ) * width );
    const std::size_t m = history.size() / static_cast<std::size_t>( history_width );
    for ( std::size_t c = 0; c < m; ++c )
    {
        const auto it = rank_of_id.find( history[c * history_width] );
        if ( it == rank_of_id.end() )
            throw std::logic_error( "migrateParticles: a contact owned by particle id " +
                                    std::to_string( history[c * history_width] ) + ", which this rank does not hold" );
        history_to[it->second].insert( history_to[it->second].end(), history.begin() + c * history_width,
                                       history.begin() + ( c + 1 ) * history_width );
    }
    const auto rows_in = comm.alltoallv( rows_to ), history_in = comm.alltoallv( history_to );
    RankRows out;
    for ( int r = 0; r < comm.size(); ++r )
    {
        out.particles.insert( out.particles.end(), rows_in[r].begin(), rows_in[r].end() );
        out.history.insert( out.history.end(), history_in[r].begin(), history_in[r].end() );
    }
    // A fixed order whatever the ranks were (ids; contacts by all their columns from the owner id on).
    out.particles = sortedRows( out.particles, width, id_column, 1 );
    out.history = sortedRows( out.history, history_width, 0, history_width );
    return out;
}
} // namespace rubble
