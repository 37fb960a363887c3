#include "StopSignals.hpp"

#include <csignal>

namespace rubble
{
namespace
{
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void onStopSignal( int sig ) { g_stop_signal = sig; }
} // namespace

StopSignals::StopSignals( BlockingCalls calls )
{
    struct sigaction sa
    {
    };
    sa.sa_handler = onStopSignal;
    sigemptyset( &sa.sa_mask );
    sa.sa_flags = calls == BlockingCalls::Restart ? SA_RESTART : 0;
    g_stop_signal = 0;
    sigaction( SIGINT, &sa, &_old_int );
    sigaction( SIGTERM, &sa, &_old_term );
}

StopSignals::~StopSignals()
{
    sigaction( SIGINT, &_old_int, nullptr );
    sigaction( SIGTERM, &_old_term, nullptr );
}

bool StopSignals::stopRequested() { return g_stop_signal != 0; }
} // namespace rubble
