#pragma once
// How many cores a process may use and how busy they are (issue 18 item 7). An OpenMP run whose
// threads share cores with other busy processes waits at every parallel region's barrier for a
// descheduled thread: a 2-thread spin-up beside one other busy process on 2 cores ran ~30x slower.
// So `rubble run` warns when its threads and the other runnable processes exceed its cores, and a
// study never starts more job threads than there are cores.
#include <string>

namespace rubble
{
// Cores this process may run on (its CPU affinity mask; the hardware threads where unknown).
int usableCores();

// Runnable processes on the machine besides this one: /proc/loadavg's running count minus one, the
// fewest of five looks over 40 ms (Linux); -1 where unknown.
int otherRunnableProcesses();

// A warning for `threads` threads on `cores` cores with `others` other runnable processes, or ""
// when they fit. Pure: tested without the machine.
std::string oversubscriptionWarning( int threads, int cores, int others );

// Jobs of `threads` threads each that may run side by side on `cores` cores: at most `requested`,
// at least 1 (a single job larger than the machine still runs, with the run's warning).
int jobSlotsThatFit( int requested, int threads, int cores );
} // namespace rubble
