#include "bench/pipeline/machine_peaks.h"

#include <gtest/gtest.h>

#include "core/common/check.h"

namespace nicobench::pipeline {
namespace {

// Small sizes: every kernel at every thread count, its rate the counted work over the best
// run's seconds.
TEST(MachinePeaksTest, MeasuresEveryKernelAtEveryThreadCount) {
  MachinePeakOptions o;
  o.threads_list = {1, 2};
  o.repetitions = 2;
  o.gemm_size = 96;
  o.triad_elements = 1 << 16;
  const std::vector<PeakMeasurement> peaks = MeasureMachinePeaks(o);
  ASSERT_EQ(peaks.size(), 6u);
  for (const PeakMeasurement& p : peaks) {
    EXPECT_GT(p.value, 0.0) << p.kernel;
    EXPECT_GT(p.seconds, 0.0) << p.kernel;
    const double work = p.kernel == "triad" ? 24.0 * p.size : 2.0 * p.size * p.size * p.size;
    EXPECT_NEAR(p.value, work / p.seconds / 1e9, 1e-9 * p.value) << p.kernel;
    EXPECT_EQ(p.unit, p.kernel == "triad" ? "GB/s" : "GFLOP/s");
  }
  EXPECT_EQ(PeakOf(peaks, "dgemm", 2), peaks[4].value);
  EXPECT_EQ(PeakOf(peaks, "dgemm", 3), 0.0);
  EXPECT_EQ(PeakOf(peaks, "hgemm", 1), 0.0);
}

TEST(MachinePeaksTest, RejectsEmptyOptions) {
  MachinePeakOptions o;
  o.threads_list.clear();
  EXPECT_THROW(MeasureMachinePeaks(o), InputError);
  o.threads_list = {1};
  o.gemm_size = 0;
  EXPECT_THROW(MeasureMachinePeaks(o), InputError);
}

}  // namespace
}  // namespace nicobench::pipeline
