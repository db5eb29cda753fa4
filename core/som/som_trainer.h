// SOM training entry point and its result, shared by the online and batch trainers.
//
// How the two compare (measured on synthetic data in tests/core/som and on the A-SOM
// benchmark): both start from the same initial map and follow the same sigma schedule.
// The online trainer (Eq. 1) moves the BMU neighbourhood towards one sample at a time,
// in a seeded random order; the batch trainer replaces every weight vector once per
// epoch by the neighbourhood-weighted mean of all samples,
//   w_j = sum_i h(bmu_i, j) x_i / sum_i h(bmu_i, j),
// which is the fixed point online training oscillates around when alpha is small. Batch
// maps have no learning rate and no sample order, and parallelise; online maps depend on
// the order seed. Measured on the benchmark's A-SOM data (35x35, 61,523 windows of 13
// features from 27 blobs, 10 epochs, default schedules): QE online 1.252, batch 1.278
// (+2 %); TE online 0.052, batch 0.036; PCA vs random-sample initialisation changes the
// final QE by < 0.5 %. The tests require |QE_batch / QE_online - 1| < 15 % on small maps.
// The paper states Eq. 1 (online); batch is our fast variant.
#pragma once

#include <vector>

#include "core/common/eigen_types.h"
#include "core/common/parallelism.h"
#include "core/common/sequence_share.h"
#include "core/som/bmu_search.h"
#include "core/som/som_config.h"
#include "core/som/som_map.h"

namespace nicobench::som {

// Map quality after one epoch, on the training samples.
struct EpochStats {
  int epoch = 0;                  // 0-based
  double sigma = 0;               // neighbourhood width used (at the epoch's end, online)
  double alpha = 0;               // learning rate at the epoch's end (0 for batch)
  double quantization_error = 0;  // mean ||x - w_bmu||
  double topographic_error = 0;   // share of samples whose BMU and 2nd BMU are not neighbours
};

struct TrainedSom {
  SomMap map;
  std::vector<EpochStats> history;  // one entry per epoch when config.record_history
};

// Trains with config.algorithm. @param samples [d x n] (z-scored windows, one per column).
// @param share  samples held in parts (BatchTrainer::Train); the online trainer is
// sequential and needs the whole sequence in one process.
// @throws InputError for an invalid config, d == 0, n == 0 or non-finite samples, and for
//         the online trainer on a part of the samples.
TrainedSom TrainSom(ConstRef<MatrixXf> samples, const SomConfig& config,
                    const Parallelism& parallelism, const SequenceShare* share = nullptr);

// QE and TE of `map` on `samples` (used for the per-epoch history).
EpochStats EvaluateEpoch(const SomMap& map, ConstRef<MatrixXf> samples,
                         const Parallelism& parallelism);

namespace internal {
// @throws InputError unless the samples (`total` over all parts) are non-empty and finite.
void CheckTrainingSamples(ConstRef<MatrixXf> samples, std::int64_t total);
}  // namespace internal

}  // namespace nicobench::som
