#include "core/stats/sample_summary.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace nicobench::stats {
namespace {

// Five values by hand: mean 3, sd sqrt(2.5), half width 2.776445 * sqrt(2.5 / 5).
TEST(SampleSummaryTest, TIntervalByHand) {
  const std::vector<double> v = {1, 2, 3, 4, 5};
  const SampleSummary s = Summarize(v);
  EXPECT_EQ(s.n, 5);
  EXPECT_DOUBLE_EQ(s.mean, 3.0);
  EXPECT_NEAR(s.sd, std::sqrt(2.5), 1e-14);
  EXPECT_NEAR(s.t_critical, 2.776445, 1e-6);
  const double half = 2.776445105 * std::sqrt(0.5);
  EXPECT_NEAR(s.low, 3.0 - half, 1e-8);
  EXPECT_NEAR(s.high, 3.0 + half, 1e-8);
  EXPECT_TRUE(s.Contains(1.5));
  EXPECT_FALSE(s.Contains(0.9));
}

TEST(SampleSummaryTest, OneValueHasNoInterval) {
  const std::vector<double> v = {0.75};
  const SampleSummary s = Summarize(v);
  EXPECT_FALSE(s.has_interval);
  EXPECT_EQ(s.sd, 0.0);
  EXPECT_EQ(s.low, 0.75);
  EXPECT_FALSE(s.Contains(0.75));
}

TEST(SampleSummaryTest, ConstantValuesGiveAPointInterval) {
  const std::vector<double> v = {0.9, 0.9, 0.9};
  const SampleSummary s = Summarize(v);
  EXPECT_TRUE(s.has_interval);
  EXPECT_EQ(s.sd, 0.0);
  EXPECT_TRUE(s.Contains(0.9));
}

}  // namespace
}  // namespace nicobench::stats
