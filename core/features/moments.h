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

// Frames per block: each block is converted to double, centred on its own mean and added
// with one rank-k update. A [57 x 512] double block (all candidates) is 233 KiB and stays in
// L2 between those steps.
inline constexpr Eigen::Index kMomentBlockFrames = 512;

// Frames per chunk: the unit of parallel work whose partials are merged in chunk order.
// Fixed (not derived from the thread count) so that every rounding is the same on 1 or 2
// threads, and on any number of ranks that each hold whole chunks.
inline constexpr Eigen::Index kMomentChunkFrames = 64 * kMomentBlockFrames;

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

// ComputeMoments over columns that arrive in consecutive pieces (for example one per MPI
// rank, in rank order). Every piece but the last must end on a kMomentBlockFrames boundary
// of the whole sequence. After Add(p0), Add(p1), ..., Result() equals ComputeMoments of the
// concatenation p0 p1 ..., bit for bit: the pieces are cut into the same blocks and chunks,
// and the same merges run in the same order. The state travels between holders as doubles
// (Save, Load). Serial.
class MomentsFold {
 public:
  explicit MomentsFold(Eigen::Index d);

  // Adds the rows `rows` (d of them) of the next columns. An empty piece may come anywhere.
  // @throws InputError as ComputeMoments, naming `what`, the row position and the column
  //   counted in the whole sequence, on a non-finite value; the fold is then unchanged.
  // @throws InternalError (NB_DEMAND) on a non-empty piece that does not start on a
  //   kMomentBlockFrames boundary (the previous piece was not the last), or on a wrong
  //   number of rows.
  void Add(ConstRef<MatrixXf> columns, std::span<const int> rows, const std::string& what);

  // The moments of all columns so far (the unfinished chunk merged in).
  Moments Result() const;
  std::int64_t columns_seen() const { return finished_.n + chunk_.n; }

  // The whole state, StateSize(d) doubles: for each of the finished chunks' merge and the
  // unfinished chunk, n, mean, the lower triangle of m (column by column), min, max.
  std::vector<double> Save() const;
  // @throws InternalError (NB_DEMAND) on a state of the wrong size or an impossible one
  //   (counts that are not whole, negative, or not on chunk boundaries).
  static MomentsFold Load(std::span<const double> state, Eigen::Index d);
  static std::size_t StateSize(Eigen::Index d);

 private:
  Moments finished_;  // the finished chunks, merged in chunk order
  Moments chunk_;     // the unfinished chunk, block by block
};

}  // namespace nicobench::features
