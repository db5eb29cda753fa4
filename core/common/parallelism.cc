#include "core/common/parallelism.h"

#include <omp.h>

#include <thread>

#include "core/common/check.h"

namespace nicobench {

Parallelism::Parallelism(int threads) {
  NB_THROW_UNLESS(threads >= 0, "threads: expected >= 0 (0 = all cores), got " << threads);
  num_threads_ = threads == 0 ? HardwareThreads() : threads;
}

int HardwareThreads() {
  const int omp = omp_get_num_procs();
  if (omp > 0) return omp;
  const unsigned hw = std::thread::hardware_concurrency();
  return hw > 0 ? static_cast<int>(hw) : 1;
}

}  // namespace nicobench
