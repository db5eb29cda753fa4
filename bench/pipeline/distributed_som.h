// The SOM stage over MPI ranks (core/distributed/communicator.h), each rank holding only its
// part of the stratified, z-scored windows (PrepareSomInputsDistributed with kParts):
//   - rank r holds a contiguous part of the global window order, starting on a multiple of
//     kWindowPartUnit windows (so its BMU blocks and the PCA's moment blocks are the ones
//     one process computes);
//   - every sum over all windows (the z-score statistics, each batch epoch's per-neuron
//     sums, the PCA's moments, the QE, the counts of the evaluation) is a fold in window
//     order that travels from rank to rank (RankShare::InOrder), so the codebooks,
//     histories and reports are one process's bits for any rank count;
//   - rank 0 writes som.h5 from the ranks' parts received one at a time.
// The online trainer (Eq. 1) is sequential: under mpirun every rank holds all the windows
// (kEveryRank) and trains the same map, with no speed-up.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <nlohmann/json_fwd.hpp>
#include <span>
#include <utility>

#include "bench/pipeline/distributed_features.h"
#include "bench/pipeline/feature_stage.h"
#include "bench/pipeline/som_stage.h"
#include "core/common/sequence_share.h"
#include "core/distributed/communicator.h"
#include "core/features/moments.h"

namespace nicobench::pipeline {

// Windows per unit of a rank's part: the PCA's moment blocks (which are whole BMU blocks).
inline constexpr std::int64_t kWindowPartUnit = features::kMomentBlockFrames;

// The part [begin, end) of `total` windows that rank `rank` of `size` holds: contiguous, in
// rank order, ContiguousRange over whole units (the last unit may be shorter). A rank may
// hold none when there are fewer units than ranks.
std::pair<std::int64_t, std::int64_t> WindowPart(std::int64_t total, int rank, int size);

// This rank's part of a sequence spread over the ranks of `world` in rank order; its folds
// are Communicator::InRankOrder, and it counts their bytes and seconds (for the stage's
// measurements).
class RankShare final : public SequenceShare {
 public:
  // `world` must outlive the share.
  RankShare(const Communicator& world, std::int64_t first, std::int64_t total)
      : world_(world), first_(first), total_(total) {}
  std::int64_t first() const override { return first_; }
  std::int64_t total() const override { return total_; }
  void InOrder(std::span<double> state,
               const std::function<void(std::span<double>)>& step) const override;
  // The bytes this rank sent and received in the folds so far (the state from the rank
  // before, to the rank after, and the final broadcast), and the seconds in them, its own
  // steps excluded (waiting for the ranks before included).
  const CommunicationVolume& folds() const { return folds_; }

 private:
  const Communicator& world_;
  std::int64_t first_;
  std::int64_t total_;
  mutable CommunicationVolume folds_;
};

// The fold volume of `share` when it is a RankShare; zero otherwise.
CommunicationVolume FoldVolumeOf(const SequenceShare* share);

// WriteSomOutputs for inputs held in parts (inputs.share set): every rank calls it; rank 0
// writes som.h5 from every rank's windows, received one rank at a time, and som.json.
// With inputs held whole it is WriteSomOutputs on rank 0.
void WriteSomOutputsOverRanks(const SomStageResult& result, const SomInputs& inputs,
                              const FeatureSets& sets, const SomStageOptions& options,
                              const nlohmann::json& provenance, const std::filesystem::path& dir,
                              const Communicator& world, CommunicationVolume* volume = nullptr);

}  // namespace nicobench::pipeline
