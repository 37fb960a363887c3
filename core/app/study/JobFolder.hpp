#pragma once
// A job folder of a study: job.toml (the resolved configuration the job runs), job.done (written
// when it finished) and the run's own files. "Is this folder current for this configuration, may
// it resume?" is answered here: a folder that ran another configuration is refused, naming it;
// configurations that differ only in keys the schema gained since, at their defaults, are the same.
#include <string>

namespace rubble
{
bool jobFolderDone( const std::string& dir );
void markJobFolderDone( const std::string& dir, const std::string& id );
// The folder holds a job.toml other than config_toml (sameJobConfig).
bool jobFolderRanOtherConfig( const std::string& dir, const std::string& config_toml );
void writeJobConfig( const std::string& dir, const std::string& config_toml );
[[noreturn]] void refuseChangedJobFolder( const std::string& id, const std::string& dir );
// Two resolved configurations are the same job: equal, or different only in keys the schema gained
// (or lost) since the older one was written, at their defaults (a new guard such as
// run.step_budget must not orphan every finished study).
bool sameJobConfig( const std::string& was, const std::string& now );
} // namespace rubble
