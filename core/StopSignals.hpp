#pragma once
// SIGINT and SIGTERM ask the running loop to stop while a StopSignals lives (the previous handlers
// come back after): the run loop checkpoints and ends, the study's job loop stops its jobs. Both
// poll stopRequested().
#include <signal.h>

namespace rubble
{
class StopSignals
{
  public:
    // Restart: a read or write the signal lands in goes on (the run loop: an HDF5 write must not
    // fail with EINTR). Interrupt: blocking waits return early so that the stop is seen at once
    // (the study's job loop sleeping in waitpid).
    enum class BlockingCalls
    {
        Restart,
        Interrupt
    };
    explicit StopSignals( BlockingCalls calls = BlockingCalls::Restart );
    ~StopSignals();
    StopSignals( const StopSignals& ) = delete;
    StopSignals& operator=( const StopSignals& ) = delete;
    static bool stopRequested();

  private:
    struct sigaction _old_int
    {
    };
    struct sigaction _old_term
    {
    };
};
} // namespace rubble
