#pragma once
// A job folder: a folder that holds one job's run — the configuration it runs (a text file in the
// folder) and a done marker written when it finished — and answers "is this folder current for
// this configuration, may it resume?" (issue 16: one helper for the study's jobs, `job.toml` +
// `job.done`, and the builder's packing steps, `stage.toml` + `done` under a work folder that
// records its parameters in `packing-parameters.txt`). Configurations that differ only in keys the
// schema gained since, at their defaults, are the same job (sameJobConfig).
#include <string>
#include <vector>

namespace rubble
{
// The names of a job folder's record: its configuration and its done marker (none: nullptr).
struct JobFiles
{
    const char* config = "job.toml";
    const char* done = "job.done";
};

// A key whose value differs between two resolved configurations; a side that lacks the key has
// its default (marked), or none ("").
struct ConfigDifference
{
    std::string key, was, now;
    bool was_default = false, now_default = false;
    std::string text() const; // "key = was -> now (default)"
};

class JobFolder
{
  public:
    explicit JobFolder( std::string dir, JobFiles files = JobFiles{} );

    bool done() const;
    std::string doneText() const; // the marker's first line ("" without one)
    void markDone( const std::string& text ) const;

    // The folder holds a configuration other than config_text: by sameJobConfig (a resolved
    // configuration), or byte for byte when exact (any other record).
    bool ranOtherConfig( const std::string& config_text, bool exact = false ) const;
    // jobConfigDifferences between the folder's configuration and config_text (none without one).
    std::vector<ConfigDifference> configDifferences( const std::string& config_text ) const;
    void writeConfig( const std::string& config_text ) const;
    std::string configPath() const;
    const std::string& dir() const { return _dir; }

  private:
    std::string _dir;
    JobFiles _files;
};

// Two resolved configurations are the same job: equal, or different only in keys the schema gained
// (or lost) since the older one was written, at their defaults (a new guard such as
// run.step_budget must not orphan every finished study).
bool sameJobConfig( const std::string& was, const std::string& now );

// The differences between two resolved configurations, in key order: what a refusal to reuse a job
// folder names.
std::vector<ConfigDifference> jobConfigDifferences( const std::string& was, const std::string& now );
} // namespace rubble
