// Count, mean, centred cross-products and range of chosen rows over all columns, in one
// deterministic parallel pass (used by the Pearson correlation and the SOM's PCA
// initialisation).
//
// The columns are cut into fixed chunks (independent of the thread count), each chunk is
// processed in cache-sized blocks that are converted to double and centred on their own
// block mean, and the centred cross-products are merged with the pairwise update of Chan,
// Golub and LeVeque:
//   M_AB = M_A + M_B + (mean_B - mean_A)(mean_B - mean_A)^T * n_A n_B / (n_A + n_B).
// Chunks are merged in chunk order, so the result is bit-identical for any thread count.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"

namespace nicobench::features {

struct Moments {
  explicit Moments(Eigen::Index d);
  std::int64_t n = 0;
  VectorXd mean;
  MatrixXd m;  // centred cross-product sum, lower triangle only
  VectorXd min;
  VectorXd max;
  bool finite = true;

  // Adds a set B with count n_b and mean mean_b whose own centred cross-products were
  // already added into `m`.
  void MergeMean(std::int64_t n_b, const VectorXd& mean_b);
  void Merge(const Moments& other);
};

// Frames per chunk: the unit of parallel work whose partials are merged in chunk order.
// Fixed (not derived from the thread count) so that every rounding is the same on 1 or 2
// threads, and on any number of ranks that each hold whole chunks.
inline constexpr Eigen::Index kMomentChunkFrames = 64 * 512;

// Moments of the rows `rows` of `columns` [variables x n] over all its columns.
// @param what  names the data in error messages ("correlation", "som samples").
// @throws InputError naming the first non-finite value (its row position and column).
Moments ComputeMoments(ConstRef<MatrixXf> columns, std::span<const int> rows,
                       const Parallelism& parallelism, const std::string& what);

// The two halves of ComputeMoments: the unmerged moments of each chunk of
// kMomentChunkFrames columns (the last one may be shorter), in chunk order; and their merge
// in that order. ComputeMoments(x) == MergeChunkMoments(ComputeChunkMoments(x)), bit for bit,
// and so is the merge of the chunk lists of consecutive column ranges that start on chunk
// boundaries, concatenated in order. @throws InputError as ComputeMoments.
std::vector<Moments> ComputeChunkMoments(ConstRef<MatrixXf> columns, std::span<const int> rows,
                                         const Parallelism& parallelism, const std::string& what);
Moments MergeChunkMoments(std::span<const Moments> chunks, Eigen::Index d);

}  // namespace nicobench::features
