#include "core/features/correlation.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "core/common/check.h"

namespace nicobench::features {
namespace {

// Frames per block: a [D x kBlock] double block of 57 candidates is 233 KiB and stays in
// L2 between its conversion, centring and the rank-k update.
constexpr Eigen::Index kBlockFrames = 512;
// Frames per chunk, the unit of parallel work. Fixed (not derived from the thread count)
// so that the merge order, and therefore every rounding, is the same on 1 or 2 threads.
constexpr Eigen::Index kChunkFrames = 64 * kBlockFrames;

// Count, mean and centred cross-product sum M (lower triangle) of a set of frames.
struct Moments {
  explicit Moments(Eigen::Index d)
      : mean(VectorXd::Zero(d)),
        m(MatrixXd::Zero(d, d)),
        min(VectorXd::Constant(d, INFINITY)),
        max(VectorXd::Constant(d, -INFINITY)) {}
  std::int64_t n = 0;
  VectorXd mean;
  MatrixXd m;
  VectorXd min;
  VectorXd max;
  bool finite = true;

  // Adds a set B with count n_b and mean mean_b whose own centred cross-products were
  // already added into `m` (Chan et al.'s pairwise update, lower triangle only).
  void MergeMean(std::int64_t n_b, const VectorXd& mean_b) {
    if (n == 0) {
      n = n_b;
      mean = mean_b;
      return;
    }
    const double n_a = static_cast<double>(n);
    const double n_total = n_a + static_cast<double>(n_b);
    const VectorXd delta = mean_b - mean;
    m.selfadjointView<Eigen::Lower>().rankUpdate(delta, n_a * static_cast<double>(n_b) / n_total);
    mean += delta * (static_cast<double>(n_b) / n_total);
    n += n_b;
  }

  void Merge(const Moments& other) {
    if (other.n == 0) return;
    m.triangularView<Eigen::Lower>() += other.m;
    MergeMean(other.n, other.mean);
    min = min.cwiseMin(other.min);
    max = max.cwiseMax(other.max);
    finite = finite && other.finite;
  }
};

bool IsContiguous(std::span<const int> rows) {
  for (std::size_t d = 1; d < rows.size(); ++d) {
    if (rows[d] != rows[0] + static_cast<int>(d)) return false;
  }
  return true;
}

// Moments of frames [begin, end) of the candidate rows, block by block.
void AccumulateChunk(ConstRef<MatrixXf> frames, std::span<const int> rows, bool contiguous,
                     Eigen::Index begin, Eigen::Index end, MatrixXd& block, Moments& out) {
  const Eigen::Index d = static_cast<Eigen::Index>(rows.size());
  for (Eigen::Index start = begin; start < end; start += kBlockFrames) {
    const Eigen::Index b = std::min(kBlockFrames, end - start);
    auto x = block.leftCols(b);
    if (contiguous) {
      x = frames.block(rows[0], start, d, b).cast<double>();
    } else {
      for (Eigen::Index k = 0; k < b; ++k) {
        const float* column = frames.data() + (start + k) * frames.outerStride();
        for (Eigen::Index i = 0; i < d; ++i) x(i, k) = static_cast<double>(column[rows[i]]);
      }
    }
    if (!x.allFinite()) {
      out.finite = false;
      return;
    }
    out.min = out.min.cwiseMin(x.rowwise().minCoeff());
    out.max = out.max.cwiseMax(x.rowwise().maxCoeff());
    // Centre the block on its own mean before squaring: no catastrophic cancellation even
    // for features with a large offset (for example a quaternion component near 1).
    const VectorXd block_mean = x.rowwise().mean();
    x.colwise() -= block_mean;
    out.m.selfadjointView<Eigen::Lower>().rankUpdate(x);
    out.MergeMean(b, block_mean);
  }
}

// Throws naming the first non-finite value (serial scan; only on the error path).
[[noreturn]] void ThrowNonFinite(ConstRef<MatrixXf> frames, std::span<const int> rows) {
  for (Eigen::Index f = 0; f < frames.cols(); ++f) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const float v = frames(rows[i], f);
      NB_THROW_UNLESS(std::isfinite(v), "correlation: candidate "
                                            << i << " (frame row " << rows[i]
                                            << "): expected finite values, got " << v
                                            << " at frame " << f);
    }
  }
  NB_DEMAND(false);
}

}  // namespace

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
  const bool contiguous = IsContiguous(candidate_rows);

  const Eigen::Index chunks = (n + kChunkFrames - 1) / kChunkFrames;
  std::vector<Moments> partial(static_cast<std::size_t>(chunks), Moments(d));
#pragma omp parallel num_threads(parallelism.num_threads())
  {
    MatrixXd block(d, kBlockFrames);  // per-thread workspace, reused across chunks
#pragma omp for schedule(dynamic, 1)
    for (Eigen::Index c = 0; c < chunks; ++c) {
      const Eigen::Index begin = c * kChunkFrames;
      const Eigen::Index end = std::min(n, begin + kChunkFrames);
      AccumulateChunk(frames, candidate_rows, contiguous, begin, end, block,
                      partial[static_cast<std::size_t>(c)]);
    }
  }

  // Merge in chunk order: the same sequence of roundings whatever the thread count.
  Moments total(d);
  for (const Moments& part : partial) {
    if (!part.finite) ThrowNonFinite(frames, candidate_rows);
    total.Merge(part);
  }
  NB_DEMAND(total.n == n);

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
