#pragma once
// The benchmarks' clock.
#include <time.h>

/// CPU time of this thread, in seconds: on a shared, oversubscribed machine it counts the work
/// done, not the time spent waiting for a core (wall-clock rates there vary by 2x from run to run).
inline double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}
