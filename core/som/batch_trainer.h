// Batch SOM training, the fast parallel variant of Eq. 1. Per epoch e:
//   1. BMUs of all samples with the current codebook (FindBmusInto: one GEMM per block of
//      samples, parallel over sample blocks with OpenMP);
//   2. per neuron k, the sum S_k of its samples and their count n_k, added in sample
//      order (parallel over neurons: each neuron's sum is one thread's, so the bits do
//      not depend on the thread count; samples held in parts continue the sums part after
//      part, SequenceShare::InOrder, so the bits do not depend on the split either);
//   3. w_j = sum_k h(k, j) S_k / sum_k h(k, j) n_k with the full Gaussian
//      h = exp(-dist^2 / (2 sigma_e^2)), sigma_e = config.sigma.At(e / (epochs - 1))
//      (a single epoch uses sigma.end). The Gaussian is separable in the grid's x and y,
//      so this is two small dense passes instead of a K x K product. A neuron whose
//      denominator underflows to 0 keeps its weight vector.
// config.alpha, config.neighbourhood_cutoff and the order seed are not used.
// Same seed and data => identical codebook on 1 or 2 threads (tested).
#pragma once

#include "core/som/bmu_search.h"
#include "core/som/som_trainer.h"

namespace nicobench::som {

class BatchTrainer {
 public:
  // @throws InputError when config.Validate() fails.
  explicit BatchTrainer(SomConfig config);

  const SomConfig& config() const { return config_; }

  // @param samples [d x n]. @param share  when not null, `samples` is this holder's part
  // of the training sequence (starting on a features::kMomentBlockFrames boundary, so the
  // BMU blocks and the PCA's moments are those of one process); every holder returns the
  // map and history one process trains on the whole sequence.
  // @throws InputError for empty or non-finite samples.
  TrainedSom Train(ConstRef<MatrixXf> samples, const Parallelism& parallelism,
                   const SequenceShare* share = nullptr) const;

 private:
  SomConfig config_;
};

}  // namespace nicobench::som
