#pragma once
// A progress line for long runs: simulated time, percent, particle-steps/s and ETA, at most once
// per interval of wall-clock time.
#include <chrono>
#include <cstdint>
#include <string>

namespace rubble
{
class Progress
{
  public:
    Progress( double t_start_s, double t_end_s, double interval_wall_s );
    // Returns true (and prints to stderr) when a line is due.
    bool update( std::uint64_t step, double t_s, std::size_t n_particles, bool force = false );
    static std::string formatDuration( double seconds ); // "1h02m03s"
    double elapsedWall() const;

  private:
    using Clock = std::chrono::steady_clock;
    double _t_start, _t_end, _interval;
    Clock::time_point _wall_start, _last_print;
    std::uint64_t _first_step = 0, _last_step = 0;
    bool _started = false;
};
} // namespace rubble
