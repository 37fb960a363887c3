#include "RunOutputs.hpp"

#include "RunFolder.hpp"

#include "core/Comm.hpp"
#include "core/Hdf5File.hpp"

#include <filesystem>

namespace rubble
{
RunOutputs::RunOutputs( std::string dir ) : _dir( std::move( dir ) ), _writes( Comm::world().writes() ) {}

void RunOutputs::resumeAt( std::uint64_t step )
{
    _last_checkpoint_step = step;
    bool final_snapshot = false;
    _snapshots = snapshotsUpTo( _dir, step, final_snapshot );
    if ( final_snapshot )
        _last_snapshot_step = step; // a finished run resumed: its final snapshot is there
}

void RunOutputs::writeSnapshot( const HostState& host, const RunMetadata& meta,
                                const std::function<void( Hdf5File& )>& extra )
{
    _last_snapshot_step = meta.step;
    if ( !_writes )
        return;
    _snapshots.push_back( rubble::writeSnapshot( stepName( _dir, "snap", meta.step ), host, meta, nullptr, extra ) );
    writeTextFileAtomic( ( std::filesystem::path( _dir ) / "snapshots.xmf" ).string(), xdmfCollection( _snapshots ) );
    _last_snapshot_step = meta.step;
}

void RunOutputs::writeCheckpoint( const HostState& host, const RunMetadata& meta, const CheckpointState& modules )
{
    _last_checkpoint_step = meta.step;
    if ( !_writes )
        return;
    rubble::writeSnapshot( stepName( _dir, "checkpoint", meta.step ), host, meta, &modules );
    keepNewestCheckpoints( _dir, 2 );
}

std::string RunOutputs::writeFailedDump( const HostState& host, const RunMetadata& meta,
                                         const CheckpointState& modules ) const
{
    const std::string path = stepName( _dir, "failed", meta.step );
    if ( _writes )
        rubble::writeSnapshot( path, host, meta, &modules );
    return path;
}

std::string RunOutputs::lastSnapshot() const { return stepName( _dir, "snap", _last_snapshot_step ); }
std::string RunOutputs::lastCheckpoint() const { return stepName( _dir, "checkpoint", _last_checkpoint_step ); }
} // namespace rubble
