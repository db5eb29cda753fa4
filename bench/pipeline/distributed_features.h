// The feature stage over MPI ranks (core/distributed/communicator.h). Every rank holds the
// whole trial table; each reads only its rows of /frames:
//   - the correlation's moments: rank r computes the chunk partials (kMomentChunkFrames
//     frames each) of its contiguous share of chunks; rank 0 merges all of them in chunk
//     order, exactly the merge one process does, so R, the linkage and the selection are
//     the same bits as one process for any rank count;
//   - the windows: rank r windows the trials that start in its rows (reading on to the end
//     of its last trial). The stratification is decided from every window's action (4
//     bytes a window, gathered to all), and each rank keeps its part of the stratified
//     windows (WindowPart, bench/pipeline/distributed_som.h) or, for the online SOM, all of
//     them; the z-scores are fitted through the parts in window order: same bits.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

#include "bench/pipeline/feature_stage.h"
#include "core/distributed/communicator.h"
#include "datasets/dataset_io.h"

namespace nicobench::pipeline {

// What rank `rank` of `size` holds of a dataset of `header`.
struct RankRows {
  std::int64_t begin = 0;       // first row of its chunks (a multiple of kMomentChunkFrames)
  std::int64_t moments_end = 0;  // end of its chunks' rows
  std::int64_t read_end = 0;     // end of the rows it reads (its last trial's end, or more)
  std::int64_t first_trial = 0;  // its trials: [first_trial, end_trial) of the table,
  std::int64_t end_trial = 0;    // those that start in [begin, moments_end)
};
RankRows PlanRankRows(const DatasetHeader& header, int rank, int size);

// A dataset as this process holds it: one process all of it; under mpirun rank r only its
// rows (PlanRankRows).
struct HeldDataset {
  std::optional<Dataset> whole;  // one process
  DatasetRows part;              // under mpirun
  RankRows plan;
  const DatasetHeader& header() const { return whole ? whole->header : part.header; }
};
// @throws InputError naming the file for an unreadable dataset.
HeldDataset HoldDataset(const std::filesystem::path& path, const Communicator& world);

// The stage's collectives (for the measurements): on rank 0 every byte gathered to it and
// broadcast from it, on another rank its own parts; seconds in the collectives (which
// include waiting for the slowest rank).
struct CommunicationVolume {
  std::int64_t bytes = 0;
  double seconds = 0.0;
};

// AnalyseFeatures (same result, every rank) on a dataset read by rows.
// @param part  rows [plan.begin, plan.read_end) of the dataset (ReadDatasetRows).
FeatureAnalysis AnalyseFeaturesDistributed(const DatasetRows& part, const RankRows& plan,
                                           double tau, const Parallelism& parallelism,
                                           const Communicator& world,
                                           CommunicationVolume* volume = nullptr);

// What each rank holds of the SOM inputs PrepareSomInputsDistributed returns: its part of
// the stratified windows (inputs.share set; the batch SOM trains on parts), or all of them
// (the online SOM, which is sequential).
enum class SomInputsHeld { kParts, kEveryRank };

// PrepareSomInputs from every rank's windows. Counts, statistics and (with kEveryRank) the
// windows are one process's bits on every rank; with kParts each rank holds the windows of
// WindowPart(total, rank, size) in stratified order.
// @throws InputError on every rank, as SomInputsFromWindows.
SomInputs PrepareSomInputsDistributed(const DatasetRows& part, const RankRows& plan,
                                      const FeatureSets& sets,
                                      const windowing::WindowParams& params, std::uint64_t seed,
                                      const Parallelism& parallelism, const Communicator& world,
                                      CommunicationVolume* volume = nullptr,
                                      SomInputsHeld held = SomInputsHeld::kParts);

// FeatureStage::Run on a dataset read by rows: the same artifacts on every rank, but for
// the SOM inputs' windows, held as `held` says. @throws InputError as FeatureStage::Run.
FeatureArtifacts RunFeatureStageDistributed(const DatasetRows& part, const RankRows& plan,
                                            const FeatureStageConfig& config,
                                            const Parallelism& parallelism,
                                            const Communicator& world, CommunicationVolume* volume,
                                            SomInputsHeld held);

}  // namespace nicobench::pipeline
