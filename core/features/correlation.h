// Pearson correlation of candidate features over all frames (paper Sec. 2.2).
//
// One deterministic parallel pass over the frames (features/moments.h): bit-identical for
// any thread count.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/features/moments.h"

namespace nicobench::features {

struct CorrelationResult {
  // Signed Pearson r, [D x D] symmetric, r_ii = 1 exactly, entries clamped to [-1, 1].
  // A constant candidate (every frame holds the same value, so r is undefined) gets the
  // documented treatment r_ij = 0 for j != i and r_ii = 1: it is never redundant with
  // anything (distance 1 to all others). It is listed in `constant` so that feature
  // selection never picks it.
  MatrixXd r;
  // Per candidate: mean and population standard deviation over all frames.
  VectorXd mean;
  VectorXd stddev;
  // Per candidate: true when the candidate is constant over all frames (min == max).
  std::vector<bool> constant;
  // Number of frames the statistics were computed from.
  Eigen::Index frames = 0;
};

// Pearson correlation of the rows `candidate_rows` of `frames` over all its columns.
//
// @param frames          [variables x frames], one frame per column (the dataset's
//                        row-major bytes mapped without a copy).
// @param candidate_rows  D row indices into `frames`, in the order R is to use.
// @param parallelism     threads for the one pass.
// @throws InputError when a row index is out of range, when there are fewer than 2
//         frames or no candidates, or when a value is not finite (the message names the
//         candidate position and row).
CorrelationResult PearsonCorrelation(ConstRef<MatrixXf> frames, std::span<const int> candidate_rows,
                                     const Parallelism& parallelism);

// The correlation from the moments of the candidates over all frames (the second half of
// PearsonCorrelation). @throws InputError when there are fewer than 2 frames.
CorrelationResult CorrelationFromMoments(const Moments& total);

// |r| element-wise: the similarity matrix R in [0, 1]^{D x D} of the paper.
MatrixXd AbsoluteCorrelation(ConstRef<MatrixXd> r);

// The condensed distance vector d_ij = 1 - |r_ij| for i < j, in SciPy's order
// (row-major upper triangle: (0,1), (0,2), ..., (0,D-1), (1,2), ...), length D(D-1)/2.
// @pre r is square and symmetric with entries in [-1, 1].
VectorXd CorrelationDistance(ConstRef<MatrixXd> r);

// Index of pair (i, j), i != j, in a condensed vector of n points (SciPy's square-to-
// condensed mapping).
inline Eigen::Index CondensedIndex(Eigen::Index n, Eigen::Index i, Eigen::Index j) {
  if (i > j) std::swap(i, j);
  return n * i - i * (i + 1) / 2 + (j - i - 1);
}

}  // namespace nicobench::features
