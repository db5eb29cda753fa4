// The online trainer's two per-sample kernels (online_trainer.h), compiled once per
// instruction set and picked at run time (ActiveIsa, core/common/isa.h):
// online_kernels_v3.cc with the build's x86-64-v3 flags, online_kernels_v4.cc with
// -march=x86-64-v4 (AVX-512). Both come from online_kernels.inc and compute every value as
// the same float operations in the same order (one FMA chain per neuron for a distance,
// one FMA per weight for an update); only the lanes per instruction differ, so v3 and v4
// give the same BMUs and the same codebook bit for bit (tested).
//
// The codebook is feature-major: wt[f * k_padded + j] is feature f of neuron j, k_padded a
// multiple of kOnlineChunk, padded neurons holding huge weights so they never win.
#pragma once

namespace nicobench::som {

// k_padded is a multiple of this: a whole number of the BMU kernel's blocks of neurons.
inline constexpr int kOnlineChunk = 128;

#define NICOBENCH_ONLINE_KERNEL_DECLARATIONS                                                    \
  /* Lowest-index argmin over j of sum_f (wt[f * k_padded + j] - x[f])^2 (float, summed   */    \
  /* f = 0, 1, ... by FMA). Every distance in full, 8 independent vectors at a time:      */    \
  /* abandoning a block once its partial sums exceed the best saved nothing on the real  */     \
  /* or the synthetic windows (the codebook streams from L2 either way) and cost branches. */   \
  int FeatureMajorBmu(const float* wt, int k_padded, int dim, const float* x);                  \
  /* The same over the neurons [j_begin, j_end) (multiples of kOnlineChunk) only; their   */    \
  /* least distance goes to *distance. Merging ranges in index order with "a strictly     */    \
  /* smaller distance wins" gives FeatureMajorBmu's neuron.                               */    \
  int FeatureMajorBmuRange(const float* wt, int k_padded, int dim, const float* x, int j_begin, \
                           int j_end, float* distance);                                         \
  /* Eq. 1 on the neurons [k_lo, k_lo + span): w = fma(coef[i], x[f] - w, w) per feature. */    \
  void UpdateRun(float* wt, int k_padded, int dim, int k_lo, int span, const float* coef,       \
                 const float* x);

namespace v3 {
NICOBENCH_ONLINE_KERNEL_DECLARATIONS
}  // namespace v3
namespace v4 {
NICOBENCH_ONLINE_KERNEL_DECLARATIONS
}  // namespace v4

#undef NICOBENCH_ONLINE_KERNEL_DECLARATIONS

}  // namespace nicobench::som
