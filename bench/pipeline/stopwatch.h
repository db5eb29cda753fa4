// Wall-clock seconds for the stage timings the pipeline reports (steady clock), and the
// process's CPU seconds (all threads, user + system) beside them: on a shared machine the
// wall time of a stage says as much about the other processes as about the stage.
#pragma once

#include <sys/resource.h>

#include <chrono>

namespace nicobench::pipeline {

using StageClock = std::chrono::steady_clock;

// Seconds from `start` to now.
inline double SecondsSince(StageClock::time_point start) {
  return std::chrono::duration<double>(StageClock::now() - start).count();
}

// User + system CPU seconds of the whole process so far (getrusage), 0 if unavailable.
inline double ProcessCpuSeconds() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  auto seconds = [](const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; };
  return seconds(usage.ru_utime) + seconds(usage.ru_stime);
}

}  // namespace nicobench::pipeline
