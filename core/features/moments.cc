#include "core/features/moments.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace nicobench::features {

Moments::Moments(Eigen::Index d)
    : mean(VectorXd::Zero(d)),
      m(MatrixXd::Zero(d, d)),
      min(VectorXd::Constant(d, INFINITY)),
      max(VectorXd::Constant(d, -INFINITY)) {}

void Moments::MergeMean(std::int64_t n_b, const VectorXd& mean_b) {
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

void Moments::Merge(const Moments& other) {
  if (other.n == 0) return;
  m.triangularView<Eigen::Lower>() += other.m;
  MergeMean(other.n, other.mean);
  min = min.cwiseMin(other.min);
  max = max.cwiseMax(other.max);
  finite = finite && other.finite;
}

namespace {

// Frames per block: a [D x kBlock] double block of 57 candidates is 233 KiB and stays in
// L2 between its conversion, centring and the rank-k update.
constexpr Eigen::Index kBlockFrames = 512;
constexpr Eigen::Index kChunkFrames = kMomentChunkFrames;
static_assert(kChunkFrames % kBlockFrames == 0);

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
[[noreturn]] void ThrowNonFinite(ConstRef<MatrixXf> frames, std::span<const int> rows,
                                 const std::string& what) {
  for (Eigen::Index f = 0; f < frames.cols(); ++f) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const float v = frames(rows[i], f);
      NB_THROW_UNLESS(std::isfinite(v), what << ": candidate "
                                            << i << " (frame row " << rows[i]
                                            << "): expected finite values, got " << v
                                            << " at frame " << f);
    }
  }
  NB_DEMAND(false);
}

}  // namespace

std::vector<Moments> ComputeChunkMoments(ConstRef<MatrixXf> frames, std::span<const int> rows,
                                         const Parallelism& parallelism, const std::string& what) {
  const Eigen::Index d = static_cast<Eigen::Index>(rows.size());
  const Eigen::Index n = frames.cols();
  const bool contiguous = IsContiguous(rows);
  const Eigen::Index chunks = (n + kChunkFrames - 1) / kChunkFrames;
  std::vector<Moments> partial(static_cast<std::size_t>(chunks), Moments(d));
#pragma omp parallel num_threads(parallelism.num_threads())
  {
    MatrixXd block(d, kBlockFrames);  // per-thread workspace, reused across chunks
#pragma omp for schedule(dynamic, 1)
    for (Eigen::Index c = 0; c < chunks; ++c) {
      const Eigen::Index begin = c * kChunkFrames;
      const Eigen::Index end = std::min(n, begin + kChunkFrames);
      AccumulateChunk(frames, rows, contiguous, begin, end, block,
                      partial[static_cast<std::size_t>(c)]);
    }
  }
  for (const Moments& part : partial) {
    if (!part.finite) ThrowNonFinite(frames, rows, what);
  }
  return partial;
}

Moments MergeChunkMoments(std::span<const Moments> chunks, Eigen::Index d) {
  // Merge in chunk order: the same sequence of roundings whatever the thread count.
  Moments total(d);
  for (const Moments& part : chunks) total.Merge(part);
  return total;
}

Moments ComputeMoments(ConstRef<MatrixXf> frames, std::span<const int> rows,
                       const Parallelism& parallelism, const std::string& what) {
  const std::vector<Moments> chunks = ComputeChunkMoments(frames, rows, parallelism, what);
  Moments total = MergeChunkMoments(chunks, static_cast<Eigen::Index>(rows.size()));
  NB_DEMAND(total.n == frames.cols());
  return total;
}

}  // namespace nicobench::features
