#pragma once
// The CPU one thread has used, in seconds (CLOCK_THREAD_CPUTIME_ID through its pthread id): the
// benches measure the loop thread alone, not the fakes beside it.
#include <pthread.h>
#include <time.h>

inline double thread_cpu_seconds(pthread_t t) {
  clockid_t id;
  if (pthread_getcpuclockid(t, &id) != 0) return 0;
  timespec ts{};
  clock_gettime(id, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}
