// The machine's own limits, measured: SGEMM and DGEMM rates of large Eigen products and the
// memory bandwidth of a STREAM-like triad, at each thread count of a list. `bench` and
// reproduce's throughput stage set every stage's figure beside the relevant one (the
// FLOP-bound stages against a GEMM peak, the streaming ones against the triad), so a user
// sees how far each stage is from the hardware.
//
//   sgemm  GFLOP/s  C = A B, float, n x n (2 n^3 FLOP); with T threads each thread multiplies
//                   its own contiguous block of B's and C's columns (Eigen itself is built with
//                   EIGEN_DONT_PARALLELIZE: our loops own the cores, as in every stage).
//   dgemm  GFLOP/s  the same in double.
//   triad  GB/s     a[i] = b[i] + s c[i] over arrays far larger than the caches, 24 bytes per
//                   double element (two reads, one write; write-allocate traffic not
//                   counted, as STREAM), the arrays split among the threads.
// Each figure is the best of `repetitions` timed runs after one untimed warm-up (a peak is
// what the machine can do, so the best run, as STREAM reports).
#pragma once

#include <string>
#include <vector>

namespace nicobench::pipeline {

struct PeakMeasurement {
  std::string kernel;  // sgemm, dgemm, triad
  int threads = 1;
  std::string unit;  // GFLOP/s or GB/s
  double value = 0.0;
  int size = 0;  // n of the product, elements per triad array
  double seconds = 0.0;  // of the best run
};

struct MachinePeakOptions {
  std::vector<int> threads_list = {1, 2};
  int repetitions = 3;
  int gemm_size = 1536;             // n; 2 n^3 = 7.2 GFLOP a product
  int triad_elements = 1 << 22;     // 4 Mi doubles per array, 3 arrays = 96 MiB (3x a 32 MiB L3)
};

// @throws InputError for sizes or repetitions < 1 or an empty thread list.
std::vector<PeakMeasurement> MeasureMachinePeaks(const MachinePeakOptions& options);

// The peak of `kernel` at `threads` in `peaks`, 0 when not measured.
double PeakOf(const std::vector<PeakMeasurement>& peaks, const std::string& kernel, int threads);

}  // namespace nicobench::pipeline
