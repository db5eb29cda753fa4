// Best- and second-best-matching units for a batch of samples (paper Sec. 3: the BMU is
// the neuron minimising the Euclidean distance to the input).
//
// Method: for blocks of kBmuBlockSamples samples, one float GEMM gives
//   D = ||w||^2 - 2 W^T X        [K x block],
// which equals ||x - w||^2 - ||x||^2, so its column argmin is the BMU. Ties go to the
// lowest neuron index; the second BMU is the lowest-index neuron other than the BMU with
// the smallest D. Blocks are processed in parallel with OpenMP; every sample's result is
// computed by the same operations whatever the thread count, so 1 and 2 threads agree
// bit for bit.
//
// Float effects: D carries a rounding error of about 1e-7 * (||w||^2 + 2 |w.x|), so two
// neurons whose true squared distances differ by less than that may rank in the opposite
// order from an exact computation. With z-scored data (|x|, |w| ~ 1..10) this only
// swaps near-ties of ~1e-5 in squared distance. The reported distances are recomputed
// exactly as ||x - w_bmu|| for the chosen BMU.
#pragma once

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/som/som_map.h"

namespace nicobench::som {

// Samples per GEMM block: D for a 35x35 map is 1225 x 128 floats (~0.6 MB), cache-sized.
inline constexpr int kBmuBlockSamples = 128;

struct BmuResult {
  VectorXi bmu;       // [n] best-matching neuron of each sample
  VectorXi second;    // [n] second-best neuron (empty when not requested or K == 1)
  VectorXf distance;  // [n] Euclidean distance ||x - w_bmu||, in z-score units
};

// BMU (and optionally second BMU) of every column of `samples`.
// @param samples [d x n], d == map.dimension(); n may be 0.
// @throws InputError on a dimension mismatch or a non-finite sample.
BmuResult FindBmus(const SomMap& map, ConstRef<MatrixXf> samples, const Parallelism& parallelism,
                   bool with_second = true);

// The kernel behind FindBmus, for trainers that hold a working codebook.
// @param codebook [d x K], squared_norms [K] (its column squared norms), samples [d x n].
// @param bmu [n] output; second [n] output or nullptr; distance [n] output or nullptr.
// @pre sizes agree (checked with NB_DEMAND), K >= 2 when second != nullptr.
void FindBmusInto(ConstRef<MatrixXf> codebook, ConstRef<VectorXf> squared_norms,
                  ConstRef<MatrixXf> samples, const Parallelism& parallelism, int* bmu, int* second,
                  float* distance);

}  // namespace nicobench::som
