#include "core/som/som_trainer.h"

#include "core/common/check.h"
#include "core/metrics/som_metrics.h"
#include "core/som/batch_trainer.h"
#include "core/som/bmu_search.h"
#include "core/som/online_trainer.h"

namespace nicobench::som {

namespace internal {
void CheckTrainingSamples(ConstRef<MatrixXf> samples, std::int64_t total) {
  NB_THROW_UNLESS(samples.rows() >= 1, "som training samples: expected dimension >= 1, got 0");
  NB_THROW_UNLESS(total >= 1, "som training samples: expected at least 1 sample, got 0");
  NB_THROW_UNLESS(samples.allFinite(),
                  "som training samples: expected finite values, got NaN or inf");
}
}  // namespace internal

TrainedSom TrainSom(ConstRef<MatrixXf> samples, const SomConfig& config,
                    const Parallelism& parallelism, const SequenceShare* share) {
  if (config.algorithm == Algorithm::kOnline) {
    NB_THROW_UNLESS(share == nullptr || share->total() == samples.cols(),
                    "som: online training: expected every sample in this process, got "
                        << samples.cols() << " of " << share->total());
    return OnlineTrainer(config).Train(samples, parallelism);
  }
  return BatchTrainer(config).Train(samples, parallelism, share);
}

EpochStats EvaluateEpoch(const SomMap& map, ConstRef<MatrixXf> samples,
                         const Parallelism& parallelism) {
  const BmuResult bmus = FindBmus(map, samples, parallelism, true);
  EpochStats stats;
  stats.quantization_error = metrics::QuantizationError(bmus);
  stats.topographic_error = metrics::TopographicError(map.grid(), bmus);
  return stats;
}

}  // namespace nicobench::som
