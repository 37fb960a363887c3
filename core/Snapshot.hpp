#pragma once
// Snapshots and checkpoints (HDF5 + XDMF sidecar). Schema version 1:
//
//   /                 attrs format="rubble", schema_version, file_kind ("snapshot"|"checkpoint"),
//                     code_version, git_describe
//   /header           attrs time_s, step, dt_s, n_particles
//   /config           the full resolved configuration (TOML text)
//   /particles/<f>    one dataset per field of ParticleState::forEachField (N or N x 3)
//   /checkpoint       only in checkpoints: everything needed to resume bitwise
//     attrs           rng_state (4 x uint64 in /checkpoint/rng_state)
//     contacts/       id_pair (M x 2 uint64), delta_s, delta_t, delta_r, normal_prev (M x 3), twist (M)
//     walls/          wall_index, particle_id (M), delta_s, delta_t, delta_r, normal_prev (M x 3), twist (M)
//     modules/<name>  float64 state vectors of stateful modules (spin controller, shaker, ...)
//   /analysis         only in snapshots of runs with analysis (kAnalysisFields, RVE tables)
//
// A reader refuses files with another schema_version, naming both versions.
#include "ParticleState.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace rubble
{
class Hdf5File;

inline constexpr std::int64_t kSnapshotSchemaVersion = 1;

struct RunMetadata
{
    double time_s = 0.0;
    std::uint64_t step = 0;
    double dt_s = 0.0;
    std::string config_toml; // resolved configuration
};

// History of persistent pair contacts, keyed by stable ids (contact/ fills and reads it).
struct PairHistoryTable
{
    std::vector<std::uint64_t> id_pair;                // 2 per contact: (id_i, id_j), id_i < id_j
    std::vector<double> delta_s, delta_r, normal_prev; // 3 per contact
    std::vector<double> twist; // 1 per contact: the twisting angle along normal_prev (rad); the file's delta_t
                               // dataset is twist x normal_prev, for readers (writeSnapshot)
    std::size_t size() const { return id_pair.size() / 2; }
    // Every column holds size() rows.
    bool columnsAgree() const
    {
        const std::size_t m = size();
        return id_pair.size() == 2 * m && delta_s.size() == 3 * m && delta_r.size() == 3 * m &&
               normal_prev.size() == 3 * m && twist.size() == m;
    }
    bool operator==( const PairHistoryTable& o ) const
    {
        return id_pair == o.id_pair && delta_s == o.delta_s && delta_r == o.delta_r && normal_prev == o.normal_prev &&
               twist == o.twist;
    }
};

// History of particle-wall contacts.
struct WallHistoryTable
{
    std::vector<std::uint64_t> wall_index, particle_id;
    std::vector<double> delta_s, delta_r, normal_prev; // 3 per contact
    std::vector<double> twist;                         // 1 per contact, as for pairs
    std::size_t size() const { return particle_id.size(); }
    bool columnsAgree() const
    {
        const std::size_t m = size();
        return wall_index.size() == m && delta_s.size() == 3 * m && delta_r.size() == 3 * m &&
               normal_prev.size() == 3 * m && twist.size() == m;
    }
    bool operator==( const WallHistoryTable& o ) const
    {
        return wall_index == o.wall_index && particle_id == o.particle_id && delta_s == o.delta_s &&
               delta_r == o.delta_r && normal_prev == o.normal_prev && twist == o.twist;
    }
};

// One contact's spring of a history table (pairs or walls) as kSpringValues doubles: delta_s,
// delta_r, normal_prev and the twist (for exchanges between MPI ranks), and back.
constexpr std::size_t kSpringValues = 10;
template <class Table>
void appendSpringValues( const Table& t, std::size_t k, std::vector<double>& out )
{
    for ( const auto* v : { &t.delta_s, &t.delta_r, &t.normal_prev } )
        out.insert( out.end(), v->begin() + 3 * k, v->begin() + 3 * k + 3 );
    out.push_back( t.twist[k] );
}
template <class Table>
void addSpringValues( Table& t, const double* values )
{
    std::vector<double>* dst[3] = { &t.delta_s, &t.delta_r, &t.normal_prev };
    for ( int f = 0; f < 3; ++f )
        dst[f]->insert( dst[f]->end(), values + 3 * f, values + 3 * f + 3 );
    t.twist.push_back( values[9] );
}

// Everything beyond particle fields that a bitwise restart needs.
// A checkpoint's pair history as blocks of the table's rows, in its order: what a run on one rank
// hands the writer instead of the whole table (96 bytes per touching contact not held at once:
// docs/performance.md, "Memory"). fill(first, count, block) appends rows [first, first + count).
struct PairHistoryBlocks
{
    std::size_t rows = 0;
    std::function<void( std::size_t first, std::size_t count, PairHistoryTable& block )> fill;
    bool active() const { return static_cast<bool>( fill ); }
};

struct CheckpointState
{
    std::array<std::uint64_t, 4> rng_state{};
    PairHistoryTable contacts;
    PairHistoryBlocks contact_blocks; // when active, written instead of `contacts` (which is then empty)
    WallHistoryTable walls;
    std::map<std::string, std::vector<double>> modules;
    bool operator==( const CheckpointState& o ) const
    {
        return rng_state == o.rng_state && contacts == o.contacts && walls == o.walls && modules == o.modules;
    }
};

struct SnapshotData
{
    HostState particles;
    RunMetadata meta;
    bool is_checkpoint = false;
    CheckpointState checkpoint; // meaningful when is_checkpoint
};

// Per-particle fields a run's analysis adds to a snapshot (/analysis/<name>; docs/file-formats.md),
// listed in its XDMF sidecar when present so that ParaView colours particles by them.
struct AnalysisField
{
    const char* name;
    int components;  // 1 (scalar) or 9 (row-major tensor)
    bool is_integer; // int32, else float64
};
inline constexpr std::array<AnalysisField, 6> kAnalysisFields = { { { "voronoi_volume", 1, false },
                                                                    { "packing_fraction", 1, false },
                                                                    { "depth", 1, false },
                                                                    { "stress", 9, false },
                                                                    { "rve", 1, true },
                                                                    { "rve_theta_deg", 1, false } } };

// One snapshot in a temporal collection (xdmfCollection: ParaView opens it as one time series).
struct XdmfEntry
{
    std::string h5_name;
    double time_s;
    std::size_t n_particles;
    bool analysis = false; // the snapshot holds the kAnalysisFields
};

// Writes <path> (HDF5, atomically) and <path without .h5>.xmf (XDMF 3 for ParaView).
// Pass a CheckpointState to write a checkpoint; `extra` may add groups of its own (e.g. /pile and
// /shape of a built rubble pile) before the file is committed. Returns the file's collection entry.
XdmfEntry writeSnapshot( const std::string& path, const HostState& particles, const RunMetadata& meta,
                         const CheckpointState* checkpoint = nullptr,
                         const std::function<void( Hdf5File& )>& extra = {} );

// Reads a snapshot or checkpoint. require_checkpoint: refuse a plain snapshot (for restarts).
SnapshotData readSnapshot( const std::string& path, bool require_checkpoint = false );

// Refuses particles no run can start from (issue 15 item 12: such files used to stop the run a
// step later, blaming run.dt_s): every field finite, radius, mass and inertia > 0, ids unique, no
// two centres at one point. Throws InputError naming the file, the first bad particle (index and
// id) and the value.
void validateParticles( const HostState& particles, const std::string& path );
// readSnapshot's particles, validated: the reader of initial.file and of a built pile.
HostState readParticleFile( const std::string& path );

// XDMF text describing the particles of one HDF5 snapshot (h5_name relative to the .xmf file).
std::string xdmfForSnapshot( const std::string& h5_name, const HostState& particles, double time_s,
                             bool analysis = false );

std::string xdmfCollection( const std::vector<XdmfEntry>& entries );
// The entry of a snapshot file already written (a resumed run lists its earlier snapshots).
XdmfEntry xdmfEntryFor( const std::string& snapshot );
bool hasAnalysisFields( const Hdf5File& f ); // every kAnalysisFields dataset is there
} // namespace rubble
