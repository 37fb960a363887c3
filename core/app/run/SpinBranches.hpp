#pragma once
// Branch checkpoints of a spin-up (SPEC "Critical spin limits", T_c3): a checkpoint each time the
// prescribed period crosses a grid mark of the branch window [spin.branch_period_min_h,
// spin.branch_period_max_h] (step spin.branch_step_h), listed in branches.csv, so that the hold
// runs of a T_c3 search branch from the spin-up instead of redoing it (docs/file-formats.md).
#include "core/Config.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace rubble
{
class SpinController;

class SpinBranches
{
  public:
    SpinBranches( const Config& config, std::string dir, bool quiet );

    // After a step from t_before to t: when the period crossed a mark, writes the checkpoint with
    // write_checkpoint(path) and adds its row to branches.csv.
    void afterStep( const SpinController& spin, double t_before, double t, std::uint64_t step,
                    const std::function<void( const std::string& path )>& write_checkpoint ) const;

    // A resumed spin-up passes the marks after its checkpoint again: their rows (and files) are rewritten.
    void dropAfter( double t ) const;

  private:
    std::string _dir;
    double _max_h = 0.0, _min_h = 0.0, _step_h = 0.01;
    bool _quiet = false;
};
} // namespace rubble
