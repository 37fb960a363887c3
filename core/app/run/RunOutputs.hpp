#pragma once
// The files a run writes as it goes (docs/file-formats.md): step-numbered snapshots and their XDMF
// collection, checkpoints (the newest two kept), and the dump of a run stopped by a health check.
// Every file is written atomically (writeSnapshot); the folder is the run's, locked by it. On
// several ranks only rank 0 writes; the others keep the same books (which step was written last).
#include "core/Snapshot.hpp"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace rubble
{
class RunOutputs
{
  public:
    explicit RunOutputs( std::string dir );

    // A run resumed from a checkpoint of `step` in this folder: snapshots after it are removed,
    // the collection lists the ones up to it.
    void resumeAt( std::uint64_t step );

    // snap_<step>.h5 (extra: more groups, e.g. the analysis fields) and snapshots.xmf.
    void writeSnapshot( const HostState& host, const RunMetadata& meta,
                        const std::function<void( Hdf5File& )>& extra = {} );
    // checkpoint_<step>.h5, then all but the newest two removed.
    void writeCheckpoint( const HostState& host, const RunMetadata& meta, const CheckpointState& modules );
    // failed_<step>.h5: the state a health check stopped (a checkpoint, to look at or restart from).
    std::string writeFailedDump( const HostState& host, const RunMetadata& meta, const CheckpointState& modules ) const;

    bool snapshotAt( std::uint64_t step ) const { return _last_snapshot_step == step; }
    bool checkpointAt( std::uint64_t step ) const { return _last_checkpoint_step == step; }
    bool anyCheckpoint() const { return _last_checkpoint_step != kNone; }
    std::string lastSnapshot() const;
    std::string lastCheckpoint() const;
    const std::string& dir() const { return _dir; }

  private:
    static constexpr std::uint64_t kNone = ~std::uint64_t( 0 );
    std::string _dir;
    std::vector<XdmfEntry> _snapshots;
    std::uint64_t _last_snapshot_step = kNone, _last_checkpoint_step = kNone;
    bool _writes = true;
};
} // namespace rubble
