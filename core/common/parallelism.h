// The thread count is an explicit parameter (--threads), never a hidden global.
// Code that runs OpenMP loops takes a Parallelism and passes num_threads() to its
// `#pragma omp parallel ... num_threads(p.num_threads())`.
#pragma once

namespace nicobench {

class Parallelism {
 public:
  // @throws InputError when threads < 0. 0 means "all hardware threads".
  explicit Parallelism(int threads);
  static Parallelism Serial() { return Parallelism(1); }
  static Parallelism All() { return Parallelism(0); }

  int num_threads() const { return num_threads_; }

 private:
  int num_threads_;
};

// Number of hardware threads this process may use.
int HardwareThreads();

}  // namespace nicobench
