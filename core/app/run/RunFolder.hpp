#pragma once
// The files of a run folder: step-numbered snapshots and checkpoints, and the comparison of the
// resolved configuration a checkpoint was written with against this run's.
#include "core/Snapshot.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace rubble
{
// "<dir>/<prefix>_<step, 10 digits>.h5"
std::string stepName( const std::string& dir, const char* prefix, std::uint64_t step );
// Files "<prefix>_<step>.h5" in dir, sorted by step.
std::vector<std::pair<std::uint64_t, std::string>> stepFiles( const std::string& dir, const std::string& prefix );
// The checkpoint with the highest step in dir, or "" when there is none.
std::string latestCheckpoint( const std::string& dir );
// The "section.key = value" lines of a resolved configuration (Config::resolvedToml), in order.
std::vector<std::string> resolvedKeyLines( const std::string& resolved_toml );
// Keys whose values differ between two resolved configurations (for the restart note).
std::vector<std::string> changedKeys( const std::string& a, const std::string& b );
// A fresh run into dir: refuses a folder holding an earlier run (a checkpoint, or the snapshots of
// a run killed before its first) unless overwrite, or resume_latest where there is no checkpoint
// (it starts again, with a note); then removes the earlier run's step files.
void clearEarlierRun( const std::string& dir, bool overwrite, bool resume_latest );
// Temporary files of a killed writer ("NAME.tmp.PID"): the folder's lock says no other process
// writes here, so every one is stale (issue 15, leftovers).
void removeStaleTemporaries( const std::string& dir );
// Removes all but the newest `keep` checkpoints (and their .xmf).
void keepNewestCheckpoints( const std::string& dir, std::size_t keep );
// A checkpoint to resume from, read whole and checked before any state changes: its particles
// must be usable (validateParticles; a failure is an IoError, "damaged checkpoint"), and the keys
// that differ from this run's resolved configuration are listed in a note.
SnapshotData readCheckpointToResume( const std::string& path, const std::string& resolved_toml );
// A resumed run's snapshot collection: the snapshots up to `step` (later ones, from after the
// checkpoint, are removed); final_snapshot: one at `step` itself is there.
std::vector<XdmfEntry> snapshotsUpTo( const std::string& dir, std::uint64_t step, bool& final_snapshot );
// --resume: restart(path) from the newest checkpoint in dir, or, when it cannot be read (a disk that
// filled up, a file damaged later), from the newest older one that can, with a note (issue 15 item
// 13); restart must read the file completely before it changes any state, so that a failed attempt
// leaves nothing behind. IoError when none can be read.
void resumeFromNewestReadable( const std::string& dir, const std::function<void( const std::string& )>& restart );
} // namespace rubble
