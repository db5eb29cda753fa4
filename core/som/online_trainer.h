// Online Kohonen training, the paper's rule (Eq. 1):
//   for each sample x (seeded random order per epoch), step n = 0 .. epochs*n - 1:
//     i* = argmin_i ||x - w_i||                      (ties: lowest index)
//     w_i += alpha(n) h(i*, i, n) (x - w_i),  h = exp(-dist(i*, i)^2 / (2 sigma(n)^2))
// with alpha and sigma evaluated at t = n / (N - 1) of config.alpha / config.sigma.
// Epoch e visits the samples in the order of Rng(Rng(seed, kSomOrder).DeriveSeed(e), e).
//
// Inherently sequential; made fast by a feature-major working copy of the codebook (the
// distance to all neurons is d contiguous, vectorised passes), Gaussian factors from a
// separable recurrence (two exp() per sample), and updates limited to neurons within
// config.neighbourhood_cutoff * sigma of the BMU. The Parallelism is used only for the
// per-epoch QE/TE evaluation.
#pragma once

#include "core/som/som_trainer.h"

namespace nicobench::som {

class OnlineTrainer {
 public:
  // @throws InputError when config.Validate() fails.
  explicit OnlineTrainer(SomConfig config);

  const SomConfig& config() const { return config_; }

  // @param samples [d x n]. @throws InputError for empty or non-finite samples.
  TrainedSom Train(ConstRef<MatrixXf> samples, const Parallelism& parallelism) const;

 private:
  SomConfig config_;
};

namespace internal {
// Neurons per chunk of the feature-major codebook; k_padded is a multiple of it.
inline constexpr int kOnlineChunk = 32;
// The online trainer's BMU kernel, exposed for tests: lowest-index argmin over j of
// sum_f (wt[f * k_padded + j] - x[f])^2 (float). wt is feature-major [d][k_padded]; padded
// neurons must hold huge weights so they never win. @pre k_padded % kOnlineChunk == 0.
int FeatureMajorBmu(const float* wt, int k_padded, int dim, const float* x);
}  // namespace internal

}  // namespace nicobench::som
