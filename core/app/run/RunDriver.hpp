#pragma once
// The run driver: the time-step loop with its outputs (the top floor; knows every module).
#include "RunFolder.hpp"

#include "core/Config.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace rubble
{
struct RunOptions
{
    std::string restart_path;   // resume from this checkpoint
    bool resume_latest = false; // resume from the newest checkpoint in output.dir (if any)
    bool quiet = false;         // no progress lines
    bool overwrite = false;     // a fresh run may replace an earlier run's files in output.dir
};

struct RunSummary
{
    std::uint64_t steps = 0; // steps taken by this invocation
    std::uint64_t final_step = 0;
    double final_time_s = 0.0;
    double wall_s = 0.0;
    double loop_s = 0.0;           // the step loop alone (no set-up, no final writes), s
    std::uint64_t list_builds = 0; // neighbour-list builds in the loop
    std::string output_dir, last_snapshot, last_checkpoint, diagnostics, collection;
    bool interrupted = false; // stopped by SIGINT/SIGTERM after writing a checkpoint
};

RunSummary runSimulation( const Config& config, const RunOptions& options );

} // namespace rubble
