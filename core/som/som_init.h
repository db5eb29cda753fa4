// Initial codebooks for SOM training.
#pragma once

#include <cstdint>

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/common/sequence_share.h"
#include "core/som/som_config.h"
#include "core/som/som_map.h"

namespace nicobench::som {

// Each neuron copies one column of `samples`, drawn with Rng(seed, Stream::kSomInit):
// without replacement when n >= K, with replacement otherwise.
// @param samples [d x n], n >= 1.  @throws InputError when n == 0 or d == 0.
// With `share`, `samples` is this holder's part of the sequence, n its total, and every
// holder gets the same map (the chosen columns travel through the parts).
SomMap RandomSampleInit(const SomGrid& grid, ConstRef<MatrixXf> samples, std::uint64_t seed,
                        const SequenceShare* share = nullptr);

// Linear initialisation: neurons spread over the plane through the sample mean spanned by
// the two leading principal components e1, e2 (eigenvalues l1 >= l2):
//   w = mean + u sqrt(l1) e1 + v sqrt(l2) e2,  u, v in [-1, 1] across the grid,
// with e1 along the longer grid side (columns when cols >= rows). Eigenvector signs are
// fixed (largest-magnitude component positive). The covariance is one parallel pass
// (features/moments.h), so the result is identical for any thread count; with `share`, a
// fold through the parts (features::MomentsFold) that gives the same bits for any split
// whose parts start on kMomentBlockFrames boundaries.
// @throws InputError when n == 0 or d == 0.
SomMap PcaInit(const SomGrid& grid, ConstRef<MatrixXf> samples, const Parallelism& parallelism,
               const SequenceShare* share = nullptr);

// Dispatches on config.initialisation.
SomMap InitialMap(const SomConfig& config, ConstRef<MatrixXf> samples,
                  const Parallelism& parallelism, const SequenceShare* share = nullptr);

}  // namespace nicobench::som
