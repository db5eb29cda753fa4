// The spread of one figure over seeds: mean, sample standard deviation and the two-sided
// Student-t confidence interval of the mean, mean +- t_{(1+level)/2, n-1} sd / sqrt(n).
#pragma once

#include <span>

namespace nicobench::stats {

struct SampleSummary {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;  // sample standard deviation (n - 1); 0 when n < 2
  double level = 0.95;
  // The t-interval of the mean; both equal the mean when n < 2 or sd = 0 (has_interval
  // says whether there was one: n >= 2).
  bool has_interval = false;
  double low = 0.0, high = 0.0;
  double t_critical = 0.0;  // t_{(1+level)/2, n-1}; 0 when n < 2

  bool Contains(double value) const { return has_interval && value >= low && value <= high; }
};

// @pre values non-empty, 0 < level < 1 (NB_DEMAND).
SampleSummary Summarize(std::span<const double> values, double level = 0.95);

}  // namespace nicobench::stats
