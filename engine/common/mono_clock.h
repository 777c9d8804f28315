/*
** mono_clock: monotonic wall-clock seconds, for durations (checkpoint
** intervals, step rates, timeouts, benchmarks).  Never for timestamps that
** are stored: those are the daemon's (server/timeutil.h).
*/
#ifndef CR_MONO_CLOCK_H
#define CR_MONO_CLOCK_H

#include <time.h>

static inline double cr_mono_s(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

#endif
