#include "bench/pipeline/machine_peaks.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "bench/pipeline/stopwatch.h"
#include "core/common/check.h"
#include "core/common/eigen_types.h"

namespace nicobench::pipeline {
namespace {

// Deterministic, well-scaled entries (no denormals, no overflow in the sums).
template <typename Matrix>
Matrix Filled(int n, int salt) {
  Matrix m(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) m(i, j) = static_cast<float>((i * 7 + j * 3 + salt) % 13 - 6) / 13.0f;
  }
  return m;
}

// Seconds of the best of `repetitions` runs after one untimed warm-up.
double BestSeconds(int repetitions, const std::function<void()>& run) {
  run();
  double best = 0.0;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = StageClock::now();
    run();
    const double s = SecondsSince(start);
    if (r == 0 || s < best) best = s;
  }
  return best;
}

// First column of block b of T blocks over n columns.
int BlockBegin(long n, int b, int blocks) { return static_cast<int>(n * b / blocks); }

template <typename Matrix>
PeakMeasurement Gemm(const char* kernel, int n, int threads, int repetitions) {
  const Matrix a = Filled<Matrix>(n, 1), b = Filled<Matrix>(n, 5);
  Matrix c = Matrix::Zero(n, n);
  const double seconds = BestSeconds(repetitions, [&] {
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int t = 0; t < threads; ++t) {
      const int begin = BlockBegin(n, t, threads), end = BlockBegin(n, t + 1, threads);
      c.middleCols(begin, end - begin).noalias() = a * b.middleCols(begin, end - begin);
    }
  });
  NB_DEMAND(std::isfinite(static_cast<double>(c.sum())));
  const double flops = 2.0 * n * static_cast<double>(n) * n;
  return {kernel, threads, "GFLOP/s", flops / seconds / 1e9, n, seconds};
}

PeakMeasurement Triad(long elements, int threads, int repetitions) {
  // Uninitialised storage, first touched by the thread that later streams through it.
  std::unique_ptr<double[]> a(new double[elements]), b(new double[elements]),
      c(new double[elements]);
  const double s = 3.0;
#pragma omp parallel for schedule(static, 1) num_threads(threads)
  for (int t = 0; t < threads; ++t) {
    for (long i = BlockBegin(elements, t, threads); i < BlockBegin(elements, t + 1, threads); ++i) {
      a[i] = 0.0;
      b[i] = 1.0;
      c[i] = 2.0;
    }
  }
  double* pa = a.get();
  const double* pb = b.get();
  const double* pc = c.get();
  const double seconds = BestSeconds(repetitions, [&] {
#pragma omp parallel for schedule(static, 1) num_threads(threads)
    for (int t = 0; t < threads; ++t) {
      const long begin = BlockBegin(elements, t, threads), end = BlockBegin(elements, t + 1, threads);
#pragma omp simd
      for (long i = begin; i < end; ++i) pa[i] = pb[i] + s * pc[i];
    }
  });
  NB_DEMAND(pa[elements - 1] == 7.0);
  const double bytes = 3.0 * sizeof(double) * static_cast<double>(elements);
  return {"triad", threads, "GB/s", bytes / seconds / 1e9, static_cast<int>(elements), seconds};
}

}  // namespace

std::vector<PeakMeasurement> MeasureMachinePeaks(const MachinePeakOptions& o) {
  NB_THROW_UNLESS(o.repetitions >= 1 && o.gemm_size >= 1 && o.triad_elements >= 1,
                  "machine peaks: expected repetitions, GEMM size and triad elements >= 1");
  NB_THROW_UNLESS(!o.threads_list.empty(), "machine peaks: expected at least one thread count");
  std::vector<PeakMeasurement> peaks;
  for (const int threads : o.threads_list) {
    NB_THROW_UNLESS(threads >= 1, "machine peaks: threads: expected >= 1, got " << threads);
    peaks.push_back(Gemm<MatrixXf>("sgemm", o.gemm_size, threads, o.repetitions));
    peaks.push_back(Gemm<MatrixXd>("dgemm", o.gemm_size, threads, o.repetitions));
    peaks.push_back(Triad(o.triad_elements, threads, o.repetitions));
  }
  return peaks;
}

double PeakOf(const std::vector<PeakMeasurement>& peaks, const std::string& kernel, int threads) {
  for (const PeakMeasurement& p : peaks) {
    if (p.kernel == kernel && p.threads == threads) return p.value;
  }
  return 0.0;
}

}  // namespace nicobench::pipeline
