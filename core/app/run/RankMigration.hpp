#pragma once
// Particles and springs that change rank when the partition is recomputed (issue 17, "migration
// carries contact history"; docs/parallel.md). Used by RankDomain at a re-cut.
//
// migrateParticles: each rank holds the rows of its own particles (`width` doubles, a key unique to
// the particle in column `key_column`: its id, or its place in the file order); given every row's
// new rank, it sends each particle that leaves it to its new rank (one all-to-all) and keeps the rest.
// routeSprings: each rank holds spring rows whose first `keys` columns name the spring (a pair:
// id_i, id_j; a wall: wall index, particle id), of which `id_columns` are particle ids; each row goes
// to the new rank of every particle it names (a pair across two ranks to both: each side evaluates
// the pair), and each rank receives each spring once (a pair sent by two ranks carries the same bits).
#include "core/Comm.hpp"

#include <functional>
#include <vector>

namespace rubble
{
// The rows of `flat` (w doubles each) sorted by their `keys` columns from `first_key` on,
// lexicographically (ties keep no particular order: pass unique keys).
std::vector<double> sortedRows( const std::vector<double>& flat, int w, int first_key, int keys );

// This rank's particles after the migration, in ascending key order.
std::vector<double> migrateParticles( const Comm& comm, const std::vector<double>& particles, int width, int key_column,
                                      const std::vector<int>& new_rank );

// The springs of this rank's particles after the migration, each once, in ascending key order.
// `rank_of_id` is the new partition (it must know every particle a spring names).
std::vector<double> routeSprings( const Comm& comm, const std::vector<double>& springs, int width, int keys,
                                  const std::vector<int>& id_columns, const std::function<int( double )>& rank_of_id );
} // namespace rubble
