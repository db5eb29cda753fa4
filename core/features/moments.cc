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
  for (Eigen::Index start = begin; start < end; start += kMomentBlockFrames) {
    const Eigen::Index b = std::min(kMomentBlockFrames, end - start);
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

// Throws naming the first non-finite value (serial scan; only on the error path). Column f
// of `frames` is frame first_frame + f of the whole sequence.
[[noreturn]] void ThrowNonFinite(ConstRef<MatrixXf> frames, std::span<const int> rows,
                                 const std::string& what, std::int64_t first_frame) {
  for (Eigen::Index f = 0; f < frames.cols(); ++f) {
    for (std::size_t i = 0; i < rows.size(); ++i) {
      const float v = frames(rows[i], f);
      NB_THROW_UNLESS(std::isfinite(v), what << ": candidate " << i << " (frame row " << rows[i]
                                             << "): expected finite values, got " << v
                                             << " at frame " << first_frame + f);
    }
  }
  NB_DEMAND(false);
}

// The n, mean, lower triangle of m, min and max of `moments`, appended to `out`.
void SaveMoments(const Moments& moments, std::vector<double>& out) {
  const Eigen::Index d = moments.mean.size();
  out.push_back(static_cast<double>(moments.n));
  out.insert(out.end(), moments.mean.data(), moments.mean.data() + d);
  for (Eigen::Index j = 0; j < d; ++j) {
    for (Eigen::Index i = j; i < d; ++i) out.push_back(moments.m(i, j));
  }
  out.insert(out.end(), moments.min.data(), moments.min.data() + d);
  out.insert(out.end(), moments.max.data(), moments.max.data() + d);
}

std::size_t SavedMomentsSize(Eigen::Index d) {
  const auto size = static_cast<std::size_t>(d);
  return 1 + 3 * size + size * (size + 1) / 2;
}

// The inverse of SaveMoments, reading from `state` at `at` (advanced past what it read).
Moments LoadMoments(std::span<const double> state, std::size_t& at, Eigen::Index d) {
  Moments moments(d);
  const double n = state[at++];
  NB_DEMAND(n >= 0 && n == std::floor(n) && n <= 0x1p53);
  moments.n = static_cast<std::int64_t>(n);
  for (Eigen::Index i = 0; i < d; ++i) moments.mean(i) = state[at++];
  for (Eigen::Index j = 0; j < d; ++j) {
    for (Eigen::Index i = j; i < d; ++i) moments.m(i, j) = state[at++];
  }
  for (Eigen::Index i = 0; i < d; ++i) moments.min(i) = state[at++];
  for (Eigen::Index i = 0; i < d; ++i) moments.max(i) = state[at++];
  return moments;
}

}  // namespace

std::vector<Moments> ComputeChunkMoments(ConstRef<MatrixXf> frames, std::span<const int> rows,
                                         const Parallelism& parallelism, const std::string& what) {
  const Eigen::Index d = static_cast<Eigen::Index>(rows.size());
  const Eigen::Index n = frames.cols();
  const bool contiguous = IsContiguous(rows);
  const Eigen::Index chunks = (n + kMomentChunkFrames - 1) / kMomentChunkFrames;
  std::vector<Moments> partial(static_cast<std::size_t>(chunks), Moments(d));
#pragma omp parallel num_threads(parallelism.num_threads())
  {
    MatrixXd block(d, kMomentBlockFrames);  // per-thread workspace, reused across chunks
#pragma omp for schedule(dynamic, 1)
    for (Eigen::Index c = 0; c < chunks; ++c) {
      const Eigen::Index begin = c * kMomentChunkFrames;
      const Eigen::Index end = std::min(n, begin + kMomentChunkFrames);
      AccumulateChunk(frames, rows, contiguous, begin, end, block,
                      partial[static_cast<std::size_t>(c)]);
    }
  }
  for (const Moments& part : partial) {
    if (!part.finite) ThrowNonFinite(frames, rows, what, 0);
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

MomentsFold::MomentsFold(Eigen::Index d) : finished_(d), chunk_(d) {}

void MomentsFold::Add(ConstRef<MatrixXf> columns, std::span<const int> rows,
                      const std::string& what) {
  const Eigen::Index d = finished_.mean.size();
  NB_DEMAND(static_cast<Eigen::Index>(rows.size()) == d);
  const Eigen::Index n = columns.cols();
  if (n == 0) return;
  // The blocks of this piece are those of the whole sequence only if it starts on one.
  NB_DEMAND(columns_seen() % kMomentBlockFrames == 0);
  // Work on copies, so that a non-finite value leaves the fold as it was.
  Moments finished = finished_;
  Moments chunk = chunk_;
  const bool contiguous = IsContiguous(rows);
  MatrixXd block(d, kMomentBlockFrames);
  for (Eigen::Index begin = 0; begin < n;) {
    // The rest of the current chunk of the whole sequence, or of the piece.
    const Eigen::Index end = std::min(n, begin + (kMomentChunkFrames - chunk.n));
    AccumulateChunk(columns, rows, contiguous, begin, end, block, chunk);
    if (!chunk.finite) ThrowNonFinite(columns, rows, what, columns_seen());
    if (chunk.n == kMomentChunkFrames) {
      finished.Merge(chunk);  // as MergeChunkMoments: in chunk order
      chunk = Moments(d);
    }
    begin = end;
  }
  finished_ = std::move(finished);
  chunk_ = std::move(chunk);
}

Moments MomentsFold::Result() const {
  Moments total = finished_;
  total.Merge(chunk_);
  return total;
}

std::size_t MomentsFold::StateSize(Eigen::Index d) { return 2 * SavedMomentsSize(d); }

std::vector<double> MomentsFold::Save() const {
  std::vector<double> state;
  state.reserve(StateSize(finished_.mean.size()));
  SaveMoments(finished_, state);
  SaveMoments(chunk_, state);
  return state;
}

MomentsFold MomentsFold::Load(std::span<const double> state, Eigen::Index d) {
  NB_DEMAND(d >= 0 && state.size() == StateSize(d));
  MomentsFold fold(d);
  std::size_t at = 0;
  fold.finished_ = LoadMoments(state, at, d);
  fold.chunk_ = LoadMoments(state, at, d);
  NB_DEMAND(fold.finished_.n % kMomentChunkFrames == 0 && fold.chunk_.n < kMomentChunkFrames);
  return fold;
}

}  // namespace nicobench::features
