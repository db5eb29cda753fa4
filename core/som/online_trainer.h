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
// config.neighbourhood_cutoff * sigma of the BMU, visited as the chords of that disc row by
// row (the neurons of its bounding rectangle left out have coefficient 0, so leaving them
// out changes no bit; tested). The two per-sample kernels, the BMU search and the update,
// have an x86-64-v4 copy with the same bits (online_kernels.h). With 2 or more threads a
// map of at least 4 chunks of neurons is split in two halves, one per thread, which
// exchange their halves' BMUs once a step: the same codebook as one thread, bit for bit.
// The Parallelism also runs the per-epoch QE/TE evaluation.
#pragma once

#include "core/som/online_kernels.h"
#include "core/som/som_trainer.h"

namespace nicobench::som {

namespace internal {
// Switchable so a test and a benchmark can set the disc against its bounding rectangle.
struct OnlineShortcuts {
  bool disc_runs = true;  // update the disc's chords row by row, not its bounding rectangle
};
}  // namespace internal

class OnlineTrainer {
 public:
  // @throws InputError when config.Validate() fails.
  explicit OnlineTrainer(SomConfig config, internal::OnlineShortcuts shortcuts = {});

  const SomConfig& config() const { return config_; }

  // @param samples [d x n]. @throws InputError for empty or non-finite samples.
  TrainedSom Train(ConstRef<MatrixXf> samples, const Parallelism& parallelism) const;

 private:
  SomConfig config_;
  internal::OnlineShortcuts shortcuts_;
};

namespace internal {
// The online trainer's BMU kernel (online_kernels.h) for the active ISA, exposed for tests:
// lowest-index argmin over j of sum_f (wt[f * k_padded + j] - x[f])^2 (float). wt is
// feature-major [d][k_padded]; padded neurons must hold huge weights so they never win.
// @pre k_padded % kOnlineChunk == 0.
int FeatureMajorBmu(const float* wt, int k_padded, int dim, const float* x);
}  // namespace internal

}  // namespace nicobench::som
