#pragma once
// Particles that change rank when the partition is recomputed (issue 17 item 2, "migration carries
// contact history"; docs/parallel.md, "Towards owned particles with halos"). A building block, not
// used by runs yet (they replicate the state; test_rank_halo_mpi runs it on real ranks).
//
// Each rank holds the rows of its own particles (`width` doubles, the id in column `id_column`) and
// the history rows of the contacts those particles own (`history_width` doubles, the owning
// particle's id in column 0; NeighbourList: the larger sphere owns a pair, ties the smaller id).
// Given every row's new rank, a rank sends each particle that leaves it, with the history rows it
// owns, to its new rank (one all-to-all), and keeps the rest: a spring goes where its pair goes.
#include "core/Comm.hpp"

#include <vector>

namespace rubble
{
struct RankRows
{
    std::vector<double> particles; // width doubles per particle, in ascending id order
    std::vector<double> history;   // history_width doubles per contact, in ascending (owner id, rest) order
};

// The rows of `flat` (w doubles each) sorted by their `keys` columns from `first_key` on,
// lexicographically (ties keep no particular order: pass unique keys).
std::vector<double> sortedRows( const std::vector<double>& flat, int w, int first_key, int keys );

RankRows migrateParticles( const Comm& comm, const std::vector<double>& particles, int width, int id_column,
                           const std::vector<int>& new_rank, const std::vector<double>& history, int history_width );
} // namespace rubble
