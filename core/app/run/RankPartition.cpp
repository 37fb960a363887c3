#include "RankPartition.hpp"

#include "core/Morton.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace rubble
{
RankPartition::RankPartition( int ranks, const std::vector<double>& x, const std::vector<std::uint64_t>& ids,
                              const std::vector<double>& cost )
    : _ranks( ranks ), _owner( ids.size(), 0 ), _particles( ranks )
{
    const std::size_t n = ids.size();
    const std::vector<std::uint64_t> code =
        mortonCodesInBoundingCube( n, [&]( std::size_t i, int d ) { return x[3 * i + d]; } );
    std::vector<Index> order( n );
    std::iota( order.begin(), order.end(), Index( 0 ) );
    std::sort( order.begin(), order.end(),
               [&]( Index a, Index b ) { return code[a] != code[b] ? code[a] < code[b] : ids[a] < ids[b]; } );
    const double total = std::accumulate( cost.begin(), cost.end(), 0.0 );
    // Rank r takes the particles whose running cost (at their middle) lies in [r, r + 1) total / P.
    double running = 0;
    for ( const Index i : order )
    {
        const double mid = running + 0.5 * cost[i];
        running += cost[i];
        const int r = total > 0 ? std::min( ranks - 1, static_cast<int>( mid / total * ranks ) ) : 0;
        _owner[i] = r;
    }
    for ( std::size_t i = 0; i < n; ++i )
        _particles[_owner[i]].push_back( static_cast<Index>( i ) );
}

double RankPartition::imbalance( const std::vector<double>& cost ) const
{
    std::vector<double> per_rank( _ranks, 0.0 );
    double total = 0;
    for ( std::size_t i = 0; i < _owner.size() && i < cost.size(); ++i )
    {
        per_rank[_owner[i]] += cost[i];
        total += cost[i];
    }
    if ( total <= 0 )
        return 1.0;
    return *std::max_element( per_rank.begin(), per_rank.end() ) / ( total / _ranks );
}
} // namespace rubble
