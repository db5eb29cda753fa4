// The ESN stage over MPI ranks (core/distributed/communicator.h).
//   - Inputs: rank r reads only its rows of the dataset (PlanRankRows) and subsamples the
//     trials that start in them. Their steps without the features (phase, frame, distance,
//     contact: 16 bytes a step) are gathered to every rank in trial order, so every rank
//     holds the same trial list as one process and decides the split from it; the features
//     stay on rank r, which encodes (BMU searches) its trials. The encoded steps (BMUs, 8
//     bytes a step more) are gathered to every rank. No rank stores reservoir inputs: the
//     passes compute u(t) from the encoded steps where they read it (ContextInputs).
//   - Training pass: every rank holds the global LockstepGroups of the training trials and
//     collects the X^T X and X^T Y of its groups (r, r + K, r + 2K, ... of the
//     kLockstepGroups: the groups run longest trials first, so interleaving balances the
//     ranks); rank 0 merges all groups' accumulators in group order, the merge one process
//     does, solves Eq. 4 and broadcasts W_out: the same bits as one process for any K.
//   - Test pass: rank r predicts its test groups the same way; the predictions (ints) are
//     gathered to every rank, which then scores them (PRA) as one process does.
//   - With the prediction readout (TrainReadoutsOverRanks, DecodeLockstepOverRanks): the
//     groups' prediction statistics travel beside X^T X and are merged in the same order;
//     the decoded test predictions and their phases are gathered to rank 0, which scores
//     them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "bench/pipeline/distributed_features.h"
#include "bench/pipeline/esn_stage.h"
#include "core/distributed/byte_buffer.h"
#include "core/distributed/communicator.h"
#include "core/esn/esn_inputs.h"
#include "core/esn/prediction_statistics.h"
#include "core/esn/primitive_prediction.h"
#include "core/esn/reservoir.h"
#include "core/esn/ridge_readout.h"
#include "core/esn/state_collection.h"

namespace nicobench::pipeline {

// ExtractDatasetTrialSteps of the dataset at `path`, on every rank, each rank reading only
// its rows. @throws InputError (on the rank that reads them) as ReadDatasetRows and
// ExtractTrialSteps.
std::vector<esn::RawTrialSteps> ReadTrialStepsDistributed(const std::filesystem::path& path,
                                                          const EsnColumnLayout& layout, int stride,
                                                          const Parallelism& parallelism,
                                                          const Communicator& world,
                                                          CommunicationVolume* volume = nullptr);
// The same from the rows this rank already holds (HoldDataset's `part` and `plan`), so a
// caller that holds them does not read them a second time beside them.
std::vector<esn::RawTrialSteps> GatherTrialSteps(const DatasetRows& part, const RankRows& plan,
                                                 const EsnColumnLayout& layout, int stride,
                                                 const Communicator& world,
                                                 CommunicationVolume* volume = nullptr);

// The trials of EncodeTrials with the BMU searches split: each rank encodes the trials
// whose features it holds (its own rows'; when every rank holds them all, its contiguous
// share, ContiguousRange), and the encoded trials (BMUs, distances, contact, and the
// ablations' extra rows) are gathered to every rank in trial order: the same bits as one
// process (each trial is encoded alone).
// @throws InputError (on the rank that encodes it) as EncodeTrials.
EncodedTrials EncodeTrialsOverRanks(const std::vector<esn::RawTrialSteps>& trials,
                                    const esn::InputEncoder& encoder,
                                    const Parallelism& parallelism, const Communicator& world,
                                    CommunicationVolume* volume = nullptr);

// SolveRidge(CollectRidgeStatistics(...), lambda) with the training pass split over the
// ranks by lockstep groups; every rank gets the same readout. `samples` (may be null)
// receives the number of training steps. `solve_seconds` (may be null) the time of Eq. 4
// on rank 0. @throws InputError (every rank) as CollectRidgeStatistics and SolveRidge.
esn::RidgeReadout TrainReadoutOverRanks(const esn::Reservoir& reservoir,
                                        std::span<const esn::SequenceRef> train, int classes,
                                        bool bias, const esn::LockstepOptions& options,
                                        double lambda, const Parallelism& parallelism,
                                        const Communicator& world, CommunicationVolume* volume,
                                        std::int64_t* samples, double* solve_seconds);

// TrainReadoutOverRanks that also trains the prediction readout in the same pass
// (CollectGroupTrainingStatistics, `targets`): rank 0 merges every group's statistics in
// group order, as one process's pass does, and solves both (Eq. 4 with `lambda`, the
// extended readout with `prediction_lambda`); every rank gets both readouts: the bits of
// one process. @throws InputError (every rank) as TrainReadoutOverRanks and
// CollectTrainingStatistics.
struct ReadoutsOverRanks {
  esn::RidgeReadout phase;
  esn::RidgeReadout prediction;
  std::int64_t samples = 0;             // recognition's training steps
  std::int64_t prediction_samples = 0;  // steps with all H targets
  double solve_seconds = 0.0;           // Eq. 4 on rank 0
  double prediction_solve_seconds = 0.0;
};
ReadoutsOverRanks TrainReadoutsOverRanks(const esn::Reservoir& reservoir,
                                         std::span<const esn::SequenceRef> train, int classes,
                                         bool bias, const esn::PredictionTargets& targets,
                                         const esn::LockstepOptions& options, double lambda,
                                         double prediction_lambda, const Parallelism& parallelism,
                                         const Communicator& world, CommunicationVolume* volume);

// PredictLockstep split over the ranks by lockstep groups; every rank gets every result.
std::vector<std::vector<int>> PredictLockstepOverRanks(const esn::Reservoir& reservoir,
                                                       const esn::RidgeReadout& readout,
                                                       std::span<const esn::SequenceRef> test,
                                                       const esn::LockstepOptions& options,
                                                       const Parallelism& parallelism,
                                                       const Communicator& world,
                                                       CommunicationVolume* volume);

// DecodePrimitivesLockstep (with the recognition readout's `phases`) split over the ranks
// by lockstep groups; rank 0 gets every sequence's decoded predictions and phases (to
// score them in order), the others those of their own groups only.
std::vector<esn::DecodedPredictions> DecodeLockstepOverRanks(
    const esn::Reservoir& reservoir, const esn::PrimitivePredictor& predictor,
    std::span<const esn::SequenceRef> test, std::span<const esn::PredictionTruth> truth,
    const esn::LockstepOptions& options, const Parallelism& parallelism,
    const esn::RidgeReadout& phase_readout, std::vector<std::vector<int>>* phases,
    const esn::TransitionSupport* support, const Communicator& world, CommunicationVolume* volume);

// One sequence's decoded predictions as bytes, and back (the same bits).
void PutDecodedPredictions(ByteWriter& out, const esn::DecodedPredictions& d);
esn::DecodedPredictions GetDecodedPredictions(ByteReader& in);

}  // namespace nicobench::pipeline
