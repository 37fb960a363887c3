#include "StopSignals.hpp"

#include <csignal>

#include <signal.h>

namespace rubble
{
namespace
{
volatile std::sig_atomic_t g_stop_signal = 0;
extern "C" void onStopSignal( int sig ) { g_stop_signal = sig; }
} // namespace

struct StopSignals::Saved
{
    struct sigaction old_int
    {
    };
    struct sigaction old_term
    {
    };
};

StopSignals::StopSignals( BlockingCalls calls ) : _saved( new Saved )
{
    struct sigaction sa
    {
    };
    sa.sa_handler = onStopSignal;
    sigemptyset( &sa.sa_mask );
    sa.sa_flags = calls == BlockingCalls::Restart ? SA_RESTART : 0;
    g_stop_signal = 0;
    sigaction( SIGINT, &sa, &_saved->old_int );
    sigaction( SIGTERM, &sa, &_saved->old_term );
}

StopSignals::~StopSignals()
{
    sigaction( SIGINT, &_saved->old_int, nullptr );
    sigaction( SIGTERM, &_saved->old_term, nullptr );
    delete _saved;
}

bool StopSignals::stopRequested() { return g_stop_signal != 0; }
} // namespace rubble
