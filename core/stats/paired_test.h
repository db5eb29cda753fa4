// Paired comparison of two conditions measured on the same seeds: the differences
// d_i = a_i - b_i, their mean with a Student-t interval (sample_summary.h), an exact
// two-sided sign test, and a two-sided paired permutation (sign-flip) test.
//
// Sign test: the zero differences are dropped; with n non-zero differences of which k are
// positive, p = min(1, 2 P(X <= min(k, n - k))), X ~ Binomial(n, 1/2); p = 1 when n = 0.
//
// Permutation test: under the null hypothesis each d_i is as likely to be -d_i. The
// statistic is |sum of d_i|; p is the share of the 2^n sign assignments whose |sum| is
// at least the observed one (the observed assignment included, so p >= 2^-n). Exact for
// n <= kExactPermutationMaxN; above that, a Monte-Carlo estimate (1 + hits) / (1 + draws)
// over `draws` random sign assignments from Rng(seed, 2^41).
//
// With n paired seeds neither test can give p below 2 / 2^n (0.0625 at n = 5).
#pragma once

#include <cstdint>
#include <span>

#include "core/stats/sample_summary.h"

namespace nicobench::stats {

inline constexpr int kExactPermutationMaxN = 20;
inline constexpr int kDefaultPermutationDraws = 10000;

double SignTestPValue(std::span<const double> differences);

struct PermutationResult {
  double p_value = 1.0;
  bool exact = true;
  std::int64_t assignments = 0;  // 2^n (exact) or the number of random draws
};
// @pre draws >= 1 (NB_DEMAND).
PermutationResult PairedPermutationTest(std::span<const double> differences,
                                        std::uint64_t seed,
                                        int draws = kDefaultPermutationDraws);

struct PairedComparison {
  SampleSummary difference;  // of a_i - b_i
  int positive = 0, negative = 0, zero = 0;
  double sign_p = 1.0;
  PermutationResult permutation;
};
// @pre a.size() == b.size() > 0 (NB_DEMAND).
PairedComparison ComparePaired(std::span<const double> a, std::span<const double> b,
                               std::uint64_t seed, double level = 0.95);

}  // namespace nicobench::stats
