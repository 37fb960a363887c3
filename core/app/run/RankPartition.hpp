#pragma once
// Which rank evaluates the contacts of which particle in a run on several MPI ranks
// (docs/parallel.md): the particles in Morton order of their positions (core/Morton.hpp), cut into
// one contiguous run per rank of equal cost, a particle's cost being 1 + its candidate contacts.
// Every rank holds every particle (the state is replicated), so every rank computes the same
// partition from the same bits, without communication.
#include "core/Types.hpp"

#include <cstdint>
#include <vector>

namespace rubble
{
class RankPartition
{
  public:
    RankPartition() = default;
    // x: 3 per particle (host), ids (to break ties of the Morton order), cost per particle.
    RankPartition( int ranks, const std::vector<double>& x, const std::vector<std::uint64_t>& ids,
                   const std::vector<double>& cost );

    int ranks() const { return _ranks; }
    std::size_t size() const { return _owner.size(); }
    int owner( std::size_t i ) const { return _owner[i]; }
    // The particles of each rank, ascending (Comm::exchangeRows's rows).
    const std::vector<std::vector<Index>>& particlesByRank() const { return _particles; }

    // max over ranks of the rank's cost / the mean cost, for these costs (1 = balanced).
    double imbalance( const std::vector<double>& cost ) const;

  private:
    int _ranks = 1;
    std::vector<int> _owner;
    std::vector<std::vector<Index>> _particles;
};
} // namespace rubble
