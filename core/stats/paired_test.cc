#include "core/stats/paired_test.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/common/check.h"
#include "core/common/random.h"

namespace nicobench::stats {
namespace {

// Relative slack for "at least the observed |sum|", so that a sign assignment giving the
// same sum in another summation order still counts.
bool AtLeast(double value, double observed) {
  return value >= observed - 1e-12 * std::max(1.0, observed);
}

// The permutation draws' stream, apart from the pipeline's (core/common/random.h), which
// stay below 2^40 + 2^8; kept here so that the dataset cache key (a hash of core/common)
// does not change with the statistics code.
constexpr std::uint64_t kPermutationStream = 1ull << 41;

}  // namespace

double SignTestPValue(std::span<const double> differences) {
  int positive = 0, n = 0;
  for (double d : differences) {
    if (d == 0.0) continue;
    ++n;
    positive += d > 0.0;
  }
  if (n == 0) return 1.0;
  const int k = std::min(positive, n - positive);
  // P(X <= k) for X ~ Binomial(n, 1/2): C(n, i) by the product rule (exact integers in
  // double for the n of a study), scaled by 2^-n.
  double cdf = 0.0, binomial = 1.0;
  for (int i = 0; i <= k; ++i) {
    cdf += std::ldexp(binomial, -n);
    binomial = binomial * (n - i) / (i + 1);
  }
  return std::min(1.0, 2.0 * cdf);
}

PermutationResult PairedPermutationTest(std::span<const double> differences, std::uint64_t seed,
                                        int draws) {
  NB_DEMAND(draws >= 1);
  const int n = static_cast<int>(differences.size());
  double observed = 0.0;
  for (double d : differences) observed += d;
  observed = std::fabs(observed);
  PermutationResult result;
  if (n <= kExactPermutationMaxN) {
    const std::uint64_t count = 1ull << n;
    std::uint64_t hits = 0;
    for (std::uint64_t mask = 0; mask < count; ++mask) {
      double sum = 0.0;
      for (int i = 0; i < n; ++i) sum += (mask >> i & 1u) ? -differences[i] : differences[i];
      hits += AtLeast(std::fabs(sum), observed);
    }
    result.exact = true;
    result.assignments = static_cast<std::int64_t>(count);
    result.p_value = static_cast<double>(hits) / static_cast<double>(count);
    return result;
  }
  Rng rng(seed, kPermutationStream);
  std::int64_t hits = 0;
  for (int draw = 0; draw < draws; ++draw) {
    double sum = 0.0;
    for (int i = 0; i < n; ++i) sum += (rng.NextU64() & 1u) ? -differences[i] : differences[i];
    hits += AtLeast(std::fabs(sum), observed);
  }
  result.exact = false;
  result.assignments = draws;
  result.p_value = (1.0 + hits) / (1.0 + draws);
  return result;
}

PairedComparison ComparePaired(std::span<const double> a, std::span<const double> b,
                               std::uint64_t seed, double level) {
  NB_DEMAND(a.size() == b.size() && !a.empty());
  std::vector<double> d(a.size());
  PairedComparison c;
  for (std::size_t i = 0; i < a.size(); ++i) {
    d[i] = a[i] - b[i];
    c.positive += d[i] > 0.0;
    c.negative += d[i] < 0.0;
    c.zero += d[i] == 0.0;
  }
  c.difference = Summarize(d, level);
  c.sign_p = SignTestPValue(d);
  c.permutation = PairedPermutationTest(d, seed);
  return c;
}

}  // namespace nicobench::stats
