#include "core/stats/sample_summary.h"

#include <cmath>

#include "core/common/check.h"
#include "core/stats/student_t.h"

namespace nicobench::stats {

SampleSummary Summarize(std::span<const double> values, double level) {
  NB_DEMAND(!values.empty() && level > 0.0 && level < 1.0);
  SampleSummary s;
  s.n = static_cast<int>(values.size());
  s.level = level;
  double sum = 0.0;
  for (double v : values) sum += v;
  s.mean = sum / s.n;
  s.low = s.high = s.mean;
  if (s.n < 2) return s;
  // Two passes: the squares of deviations, not of values, keep small spreads exact.
  double sum_sq = 0.0;
  for (double v : values) sum_sq += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(sum_sq / (s.n - 1));
  s.t_critical = StudentTQuantile(0.5 * (1.0 + level), s.n - 1);
  const double half = s.t_critical * s.sd / std::sqrt(static_cast<double>(s.n));
  s.has_interval = true;
  s.low = s.mean - half;
  s.high = s.mean + half;
  return s;
}

}  // namespace nicobench::stats
