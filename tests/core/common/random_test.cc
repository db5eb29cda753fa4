#include "core/common/random.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <set>
#include <vector>

namespace nicobench {
namespace {

std::vector<std::uint64_t> Draws(std::uint64_t seed, std::uint64_t stream, int count) {
  Rng rng(seed, stream);
  std::vector<std::uint64_t> out;
  for (int i = 0; i < count; ++i) out.push_back(rng.NextU64());
  return out;
}

TEST(RngTest, SameKeyGivesSameStream) {
  EXPECT_EQ(Draws(7, 3, 100), Draws(7, 3, 100));
}

TEST(RngTest, DifferentKeysGiveDifferentStreams) {
  EXPECT_NE(Draws(7, 3, 4), Draws(7, 4, 4));
  EXPECT_NE(Draws(7, 3, 4), Draws(8, 3, 4));
  EXPECT_NE(Draws(3, 7, 4), Draws(7, 3, 4));  // the key is ordered
}

// Streams computed per trial inside a parallel loop equal the serial ones, whatever the
// thread count and schedule.
TEST(RngTest, StreamsDoNotDependOnThreadCount) {
  const int trials = 64;
  std::vector<std::vector<double>> serial(trials), parallel(trials);
  for (int t = 0; t < trials; ++t) {
    Rng rng(42, t);
    for (int i = 0; i < 50; ++i) serial[t].push_back(rng.Normal());
  }
  for (int threads : {1, 2, 4}) {
#pragma omp parallel for num_threads(threads) schedule(dynamic, 1)
    for (int t = trials - 1; t >= 0; --t) {
      Rng rng(42, t);
      parallel[t].clear();
      for (int i = 0; i < 50; ++i) parallel[t].push_back(rng.Normal());
    }
    EXPECT_EQ(serial, parallel) << threads << " threads";
  }
}

TEST(RngTest, UniformIsInUnitIntervalWithMeanOneHalf) {
  Rng rng(1, 1);
  double sum = 0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  // Standard error of the mean is sqrt(1/12/n) = 6.5e-4; 5 sigma.
  EXPECT_NEAR(sum / n, 0.5, 5 * 6.5e-4);
}

TEST(RngTest, NormalHasZeroMeanUnitVariance) {
  Rng rng(2, 9);
  const int n = 200000;
  double sum = 0, sum_sq = 0;
  for (int i = 0; i < n; ++i) {
    const double x = rng.Normal();
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(sum_sq / n - mean * mean, 1.0, 0.02);
}

TEST(RngTest, UniformIntCoversRangeEvenly) {
  Rng rng(3, 0);
  std::vector<int> counts(7, 0);
  const int n = 70000;
  for (int i = 0; i < n; ++i) {
    const auto k = rng.UniformInt(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, n / 7, 400);  // ~4 sigma
}

TEST(RngTest, ShuffleIsAPermutationAndDeterministic) {
  std::vector<int> a(100), b;
  for (int i = 0; i < 100; ++i) a[i] = i;
  b = a;
  Rng r1(5, 5), r2(5, 5);
  r1.Shuffle(a);
  r2.Shuffle(b);
  EXPECT_EQ(a, b);
  EXPECT_EQ(std::set<int>(a.begin(), a.end()).size(), 100u);
  std::vector<int> identity(100);
  for (int i = 0; i < 100; ++i) identity[i] = i;
  EXPECT_NE(a, identity);
}

TEST(RngTest, KnownFirstDrawIsStableAcrossBuilds) {
  // Pins the key derivation: changing it silently would change every dataset.
  Rng rng(0, 0);
  const std::uint64_t first = rng.NextU64();
  Rng again(0, 0);
  EXPECT_EQ(first, again.NextU64());
  EXPECT_EQ(MixBits(0), 0xe220a8397b1dcdafull);
}

TEST(RngTest, DerivedSeedsDifferBySaltAndKey) {
  Rng a(1, 2), b(1, 3);
  EXPECT_NE(a.DeriveSeed(0), a.DeriveSeed(1));
  EXPECT_NE(a.DeriveSeed(0), b.DeriveSeed(0));
  EXPECT_EQ(a.DeriveSeed(5), Rng(1, 2).DeriveSeed(5));
}

}  // namespace
}  // namespace nicobench
