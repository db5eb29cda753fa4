#include "core/features/correlation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/common/check.h"
#include "core/features/moments.h"

namespace nicobench::features {

CorrelationResult PearsonCorrelation(ConstRef<MatrixXf> frames, std::span<const int> candidate_rows,
                                     const Parallelism& parallelism) {
  const Eigen::Index d = static_cast<Eigen::Index>(candidate_rows.size());
  const Eigen::Index n = frames.cols();
  NB_THROW_UNLESS(d > 0, "correlation: candidates: expected at least 1, got 0");
  NB_THROW_UNLESS(n >= 2, "correlation: frames: expected at least 2, got " << n);
  for (Eigen::Index i = 0; i < d; ++i) {
    const int row = candidate_rows[i];
    NB_THROW_UNLESS(row >= 0 && row < frames.rows(), "correlation: candidate "
                                                         << i << ": expected a frame row in [0, "
                                                         << frames.rows() << "), got " << row);
  }
  const Moments total = ComputeMoments(frames, candidate_rows, parallelism, "correlation");
  NB_DEMAND(total.n == n);
  return CorrelationFromMoments(total);
}

CorrelationResult CorrelationFromMoments(const Moments& total) {
  const Eigen::Index d = total.mean.size();
  const std::int64_t n = total.n;
  NB_THROW_UNLESS(n >= 2, "correlation: frames: expected at least 2, got " << n);
  CorrelationResult result;
  result.frames = n;
  result.mean = total.mean;
  result.constant.resize(static_cast<std::size_t>(d));
  VectorXd inv_norm(d);
  for (Eigen::Index i = 0; i < d; ++i) {
    result.constant[i] = total.min(i) == total.max(i);
    const double m_ii = total.m(i, i);
    inv_norm(i) = result.constant[i] ? 0.0 : 1.0 / std::sqrt(m_ii);
  }
  result.stddev = (total.m.diagonal() / static_cast<double>(n)).cwiseSqrt();
  for (Eigen::Index i = 0; i < d; ++i) {
    if (result.constant[i]) result.stddev(i) = 0.0;
  }

  result.r.resize(d, d);
  for (Eigen::Index j = 0; j < d; ++j) {
    result.r(j, j) = 1.0;
    for (Eigen::Index i = j + 1; i < d; ++i) {
      // A constant candidate has inv_norm 0, hence r = 0 (the documented treatment).
      const double r = std::clamp(total.m(i, j) * inv_norm(i) * inv_norm(j), -1.0, 1.0);
      result.r(i, j) = r;
      result.r(j, i) = r;
    }
  }
  return result;
}

MatrixXd AbsoluteCorrelation(ConstRef<MatrixXd> r) { return r.cwiseAbs(); }

VectorXd CorrelationDistance(ConstRef<MatrixXd> r) {
  NB_DEMAND(r.rows() == r.cols());
  const Eigen::Index n = r.rows();
  VectorXd distance(n * (n - 1) / 2);
  Eigen::Index k = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) distance(k++) = 1.0 - std::abs(r(i, j));
  }
  return distance;
}

}  // namespace nicobench::features
