#include "core/stats/paired_test.h"

#include <gtest/gtest.h>

#include <vector>

namespace nicobench::stats {
namespace {

// d = {1, 2, 3}: the 8 sign assignments sum to 6, 4, 2, 0, 0, -2, -4, -6; two reach
// |sum| >= 6, so p = 2/8. The sign test: 3 of 3 positive, p = 2 (1/2)^3 = 0.25.
TEST(PairedTestTest, HandComputedAllPositive) {
  const std::vector<double> d = {1, 2, 3};
  const PermutationResult p = PairedPermutationTest(d, 0);
  EXPECT_TRUE(p.exact);
  EXPECT_EQ(p.assignments, 8);
  EXPECT_DOUBLE_EQ(p.p_value, 0.25);
  EXPECT_DOUBLE_EQ(SignTestPValue(d), 0.25);
}

// d = {2, -1, 3}: sums of +-2 +-1 +-3 are 6, 0, 4, -2, 2, -4, 0, -6; |sum| >= 4 four
// times: p = 0.5. Sign test: 2 of 3 positive, p = 2 P(X <= 1) = 2 (1 + 3) / 8 = 1.
TEST(PairedTestTest, HandComputedMixedSigns) {
  const std::vector<double> d = {2, -1, 3};
  EXPECT_DOUBLE_EQ(PairedPermutationTest(d, 0).p_value, 0.5);
  EXPECT_DOUBLE_EQ(SignTestPValue(d), 1.0);
}

// Six positives of seven non-zero (the zero is dropped): 2 (1 + 7) / 128 = 0.125.
TEST(PairedTestTest, SignTestDropsZeros) {
  const std::vector<double> d = {0.1, 0.2, 0.0, 0.3, -0.05, 0.4, 0.5, 0.6};
  EXPECT_DOUBLE_EQ(SignTestPValue(d), 0.125);
  EXPECT_DOUBLE_EQ(SignTestPValue(std::vector<double>{0.0, 0.0}), 1.0);
}

// At n = 5 the smallest two-sided p is 2 / 32.
TEST(PairedTestTest, SmallestPValueAtFiveSeeds) {
  const std::vector<double> d = {0.01, 0.02, 0.015, 0.03, 0.012};
  EXPECT_DOUBLE_EQ(PairedPermutationTest(d, 0).p_value, 0.0625);
  EXPECT_DOUBLE_EQ(SignTestPValue(d), 0.0625);
}

// Above the exact limit: a seeded Monte-Carlo estimate, reproducible and close to exact.
TEST(PairedTestTest, MonteCarloIsSeededAndNearTheExactValue) {
  std::vector<double> d;
  for (int i = 0; i < 22; ++i) d.push_back((i % 3 == 0 ? -1.0 : 1.0) * (1.0 + 0.1 * i));
  const PermutationResult a = PairedPermutationTest(d, 7);
  const PermutationResult b = PairedPermutationTest(d, 7);
  EXPECT_FALSE(a.exact);
  EXPECT_EQ(a.assignments, kDefaultPermutationDraws);
  EXPECT_EQ(a.p_value, b.p_value);
  // The exact p of these 22 differences, by enumerating all 2^22 assignments here.
  double observed = 0.0;
  for (double v : d) observed += v;
  std::int64_t hits = 0;
  const std::uint64_t count = 1ull << d.size();
  for (std::uint64_t mask = 0; mask < count; ++mask) {
    double sum = 0.0;
    for (std::size_t i = 0; i < d.size(); ++i) sum += (mask >> i & 1u) ? -d[i] : d[i];
    hits += std::abs(sum) >= std::abs(observed) - 1e-9;
  }
  const double exact = static_cast<double>(hits) / static_cast<double>(count);
  EXPECT_NEAR(a.p_value, exact, 0.02);  // > 4 standard errors at 10,000 draws
}

TEST(PairedTestTest, ComparePairedCountsAndInterval) {
  const std::vector<double> a = {0.80, 0.82, 0.85, 0.81};
  const std::vector<double> b = {0.78, 0.82, 0.80, 0.80};
  const PairedComparison c = ComparePaired(a, b, 0);
  EXPECT_EQ(c.positive, 3);
  EXPECT_EQ(c.zero, 1);
  EXPECT_EQ(c.negative, 0);
  EXPECT_NEAR(c.difference.mean, 0.02, 1e-12);
  EXPECT_TRUE(c.difference.has_interval);
  EXPECT_LT(c.difference.low, c.difference.mean);
  EXPECT_DOUBLE_EQ(c.sign_p, 0.25);
  EXPECT_EQ(c.permutation.assignments, 16);
}

}  // namespace
}  // namespace nicobench::stats
