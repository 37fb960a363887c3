#pragma once
// How many cores a process may use and how busy they are (issue 18 item 7). An OpenMP run whose
// threads share cores with other busy processes waits at every parallel region's barrier for a
// descheduled thread: a 2-thread spin-up beside one other busy process on 2 cores ran ~30x slower.
// So `rubble run` warns when its threads and the other runnable processes exceed its cores, and a
// study never starts more job threads than there are cores.
#include <string>

#include <sched.h>

namespace rubble
{
// The CPUs this process was started on: its affinity mask, or, where OMP_PROC_BIND has made
// libgomp bind the initial thread to one place before main, the union of the OpenMP places (which
// libgomp computed from the mask it was started with). Empty where unknown.
cpu_set_t processCpus();

// Sets this thread's CPU affinity to `cpus` (nothing where empty). Called before this process
// starts another program (rubble's restart with a wait policy, a study's job), which would
// otherwise inherit the one CPU libgomp bound this thread to.
void allowCpus( const cpu_set_t& cpus );

// The CPU time a control group lets its processes use, in cores, from Linux's CPU bandwidth
// control: cgroup v2 `cpu.max` ("200000 100000" = 2 cores, "max 100000" = no limit), v1
// `cpu.cfs_quota_us` / `cpu.cfs_period_us` (quota -1 = no limit). 0 = no limit or unreadable.
double cpuLimitFromCpuMax( const std::string& cpu_max );
double cpuLimitFromCfs( const std::string& quota_us, const std::string& period_us );

// The tightest CPU limit of the control group named in `proc_self_cgroup` (the text of
// /proc/self/cgroup) and of its ancestors, read under `cgroup_root`; 0 = none. A container started
// with `docker run --cpus=2` on a 64-core node has 64 CPUs in its affinity mask and 2 cores of time.
double cgroupCpuLimit( const std::string& proc_self_cgroup, const std::string& cgroup_root );
double cgroupCpuLimit(); // this process's (/proc/self/cgroup, /sys/fs/cgroup)

// Cores this process may use: processCpus() counted (the hardware threads where unknown), and no
// more than its control group's CPU limit allows (rounded down, at least 1).
int usableCores();

// Runnable processes on the machine besides this one: /proc/loadavg's running count minus one, the
// fewest of five looks over 40 ms (Linux); -1 where unknown.
int otherRunnableProcesses();

// A warning for `threads` threads on `cores` cores with `others` other runnable processes, or ""
// when they fit. Pure: tested without the machine.
std::string oversubscriptionWarning( int threads, int cores, int others );

// The OpenMP wait policy a host run should use: "passive" (threads that reach a barrier sleep
// instead of spinning) where its threads do not fit beside the other runnable processes, "" (the
// runtime's default) where they do. Measured (docs/performance.md, "Shared cores"): the demo pile
// on 2 threads beside three busy processes on 2 cores, 1.2-1.4e5 particle-steps/s spinning, 3.0-3.3e5
// passive (1 thread: 3.8e5); on idle cores passive costs 28%, so it is not chosen there. Pure.
std::string waitPolicyFor( int threads, int cores, int others );

// Sets OMP_WAIT_POLICY to waitPolicyFor(threads, usableCores(), the other
// runnable processes now) unless the user set it. Returns the policy set ("" = none). libgomp reads
// the variable when it loads, so the caller must start the program again for it to take effect.
std::string chooseWaitPolicy( int threads );

// Jobs of `threads` threads each that may run side by side on `cores` cores: at most `requested`,
// at least 1 (a single job larger than the machine still runs, with the run's warning).
int jobSlotsThatFit( int requested, int threads, int cores );
} // namespace rubble
