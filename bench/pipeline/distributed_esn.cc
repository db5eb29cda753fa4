#include "bench/pipeline/distributed_esn.h"

#include <algorithm>
#include <optional>
#include <string>
#include <utility>

#include "bench/pipeline/stopwatch.h"
#include "core/common/check.h"
#include "core/distributed/byte_buffer.h"
#include "datasets/dataset_io.h"

namespace nicobench::pipeline {
namespace {

// A trial's steps without its features (which stay on the rank that read them).
void PutStepsWithoutFeatures(ByteWriter& out, const esn::RawTrialSteps& t) {
  out.Put(t.trial_id);
  out.Put(t.action);
  out.PutVector(t.frame);
  out.PutVector(t.phase);
  PutMatrix(out, t.distance);
  PutMatrix(out, t.contact);
}

esn::RawTrialSteps GetStepsWithoutFeatures(ByteReader& in) {
  esn::RawTrialSteps t;
  t.trial_id = in.Get<int>();
  t.action = in.Get<int>();
  t.frame = in.GetVector<int>();
  t.phase = in.GetVector<int>();
  t.distance = GetMatrix<VectorXf>(in);
  t.contact = GetMatrix<VectorXf>(in);
  return t;
}

// Bytes of a collective for the measurements: on rank 0 everything gathered to it and sent
// from it; on another rank what it sent and received.
void Count(CommunicationVolume* volume, std::size_t bytes, StageClock::time_point start) {
  if (volume == nullptr) return;
  volume->bytes += static_cast<std::int64_t>(bytes);
  volume->seconds += SecondsSince(start);
}

std::size_t TotalSize(const std::vector<std::string>& parts) {
  std::size_t total = 0;
  for (const std::string& part : parts) total += part.size();
  return total;
}

// AllGather's traffic seen from this rank.
std::size_t AllGatherBytes(const Communicator& world, const std::vector<std::string>& parts,
                           const std::string& local) {
  const std::size_t all = TotalSize(parts);
  return world.is_root() ? (all - local.size()) + all * static_cast<std::size_t>(world.size() - 1)
                         : local.size() + all;
}

// An accumulator's samples, the lower triangle of X^T X column by column and X^T Y; and back.
void PutAccumulator(ByteWriter& out, const esn::RidgeAccumulator& acc) {
  const int features = acc.features();
  out.Put(acc.samples());
  for (int j = 0; j < features; ++j) {
    out.Put(acc.xtx_lower().col(j).data() + j, static_cast<std::size_t>(features - j));
  }
  out.Put(acc.xty().data(), static_cast<std::size_t>(acc.xty().size()));
}

esn::RidgeAccumulator GetAccumulator(ByteReader& in, int units, int classes, bool bias,
                                     esn::XtxPrecision precision) {
  const int features = units + (bias ? 1 : 0);
  const auto n = in.Get<std::int64_t>();
  MatrixXd xtx = MatrixXd::Zero(features, features);
  for (int j = 0; j < features; ++j) {
    in.Get(xtx.col(j).data() + j, static_cast<std::size_t>(features - j));
  }
  MatrixXd xty(features, classes);
  in.Get(xty.data(), static_cast<std::size_t>(xty.size()));
  return esn::RidgeAccumulator::FromSums(units, bias, std::move(xtx), std::move(xty), n, precision);
}

// The lockstep groups of `rank`: r, r + size, r + 2 size, ... Groups hold the trials
// sorted longest first, so interleaving balances the ranks' steps better than contiguous
// shares; rank 0 merges by group index whatever the assignment.
std::vector<int> GroupsOfRank(int rank, int size) {
  std::vector<int> groups;
  for (int g = rank; g < esn::kLockstepGroups; g += size) groups.push_back(g);
  return groups;
}

}  // namespace

std::vector<esn::RawTrialSteps> ReadTrialStepsDistributed(const std::filesystem::path& path,
                                                          const EsnColumnLayout& layout, int stride,
                                                          const Parallelism& /*parallelism*/,
                                                          const Communicator& world,
                                                          CommunicationVolume* volume) {
  const RankRows plan = PlanRankRows(ReadDatasetHeader(path), world.rank(), world.size());
  const DatasetRows part = ReadDatasetRows(path, plan.begin, plan.read_end);
  return GatherTrialSteps(part, plan, layout, stride, world, volume);
}

std::vector<esn::RawTrialSteps> GatherTrialSteps(const DatasetRows& part, const RankRows& plan,
                                                 const EsnColumnLayout& layout, int stride,
                                                 const Communicator& world,
                                                 CommunicationVolume* volume) {
  NB_DEMAND(part.first_row == plan.begin);
  std::vector<std::int64_t> starts, lengths;
  std::vector<int> actions;
  for (std::int64_t i = plan.first_trial; i < plan.end_trial; ++i) {
    const TrialRecord& t = part.header.trials[static_cast<std::size_t>(i)];
    starts.push_back(t.start - part.first_row);
    lengths.push_back(t.length);
    actions.push_back(t.action);
  }
  std::vector<esn::RawTrialSteps> mine = ExtractTrialSteps(
      part.FrameColumns(), part.phases, starts, lengths, actions, layout, stride);
  ByteWriter local;
  local.Put(static_cast<std::int64_t>(mine.size()));
  for (esn::RawTrialSteps& t : mine) {
    t.trial_id += static_cast<int>(plan.first_trial);  // numbered in the whole trial table
    PutStepsWithoutFeatures(local, t);
  }
  const auto start = StageClock::now();
  const std::vector<std::string> parts = world.AllGather(local.data());
  Count(volume, AllGatherBytes(world, parts, local.data()), start);
  std::vector<esn::RawTrialSteps> all;
  all.reserve(part.header.trials.size());
  for (int r = 0; r < world.size(); ++r) {
    ByteReader in(parts[static_cast<std::size_t>(r)]);
    const auto n = in.Get<std::int64_t>();
    for (std::int64_t i = 0; i < n; ++i) {
      esn::RawTrialSteps t = GetStepsWithoutFeatures(in);
      all.push_back(r == world.rank() ? std::move(mine[static_cast<std::size_t>(i)])
                                      : std::move(t));
    }
    NB_DEMAND(in.done());
  }
  NB_DEMAND(all.size() == part.header.trials.size());
  return all;
}

namespace {

void PutEncoded(ByteWriter& out, const esn::EncodedTrial& e) {
  out.Put(e.trial_id);
  out.Put(e.action);
  out.PutVector(e.frame);
  out.PutVector(e.phase);
  out.PutVector(e.arm_bmu);
  out.PutVector(e.hand_bmu);
  PutMatrix(out, e.distance);
  PutMatrix(out, e.contact);
  out.PutVector(e.combined_bmu);
  PutMatrix(out, e.z_features);
}

esn::EncodedTrial GetEncoded(ByteReader& in) {
  esn::EncodedTrial e;
  e.trial_id = in.Get<int>();
  e.action = in.Get<int>();
  e.frame = in.GetVector<int>();
  e.phase = in.GetVector<int>();
  e.arm_bmu = in.GetVector<int>();
  e.hand_bmu = in.GetVector<int>();
  e.distance = GetMatrix<VectorXf>(in);
  e.contact = GetMatrix<VectorXf>(in);
  e.combined_bmu = in.GetVector<int>();
  e.z_features = GetMatrix<MatrixXf>(in);
  return e;
}

}  // namespace

EncodedTrials EncodeTrialsOverRanks(const std::vector<esn::RawTrialSteps>& trials,
                                    const esn::InputEncoder& encoder,
                                    const Parallelism& parallelism, const Communicator& world,
                                    CommunicationVolume* volume) {
  const bool holds_all = std::all_of(trials.begin(), trials.end(),
                                     [](const esn::RawTrialSteps& t) { return t.has_features(); });
  std::vector<int> which;
  if (world.AllTrue(holds_all)) {
    const auto [begin, end] =
        ContiguousRange(static_cast<std::int64_t>(trials.size()), world.rank(), world.size());
    for (auto i = begin; i < end; ++i) which.push_back(static_cast<int>(i));
  } else {
    for (std::size_t i = 0; i < trials.size(); ++i) {
      if (trials[i].has_features()) which.push_back(static_cast<int>(i));
    }
  }
  std::vector<esn::RawTrialSteps> mine;
  for (int i : which) mine.push_back(trials[static_cast<std::size_t>(i)]);
  EncodedTrials local = EncodeTrials(mine, encoder, parallelism);
  mine.clear();
  ByteWriter out;
  out.Put(static_cast<std::int64_t>(which.size()));
  for (std::size_t k = 0; k < which.size(); ++k) {
    out.Put(which[k]);
    PutEncoded(out, local.trials[k]);
  }
  local = {};
  const auto start = StageClock::now();
  const std::vector<std::string> parts = world.AllGather(out.data());
  Count(volume, AllGatherBytes(world, parts, out.data()), start);
  EncodedTrials all;
  all.trials.resize(trials.size());
  std::vector<char> seen(trials.size(), 0);
  for (const std::string& bytes : parts) {
    ByteReader in(bytes);
    const auto n = in.Get<std::int64_t>();
    for (std::int64_t k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(in.Get<int>());
      NB_DEMAND(i < trials.size() && !seen[i]);  // every trial encoded by one rank
      seen[i] = 1;
      all.trials[i] = GetEncoded(in);
    }
    NB_DEMAND(in.done());
  }
  NB_DEMAND(std::all_of(seen.begin(), seen.end(), [](char s) { return s != 0; }));
  return all;
}

esn::RidgeReadout TrainReadoutOverRanks(const esn::Reservoir& reservoir,
                                        std::span<const esn::SequenceRef> train, int classes,
                                        bool bias, const esn::LockstepOptions& options,
                                        double lambda, const Parallelism& parallelism,
                                        const Communicator& world, CommunicationVolume* volume,
                                        std::int64_t* samples, double* solve_seconds) {
  // Errors every rank sees alike, before any collective (SolveRidge's own checks run on
  // rank 0 only).
  NB_THROW_UNLESS(lambda >= 0.0, "readout.lambda: expected >= 0, got " << lambda);
  const std::int64_t steps = esn::CountScoredSteps(train, options.warmup_steps);
  NB_THROW_UNLESS(steps > 0, "readout: no training samples were collected");
  std::vector<esn::RidgeAccumulator> mine =
      esn::CollectGroupRidgeStatistics(reservoir, train, classes, bias, options, parallelism,
                                       GroupsOfRank(world.rank(), world.size()));
  const int features = reservoir.units() + (bias ? 1 : 0);
  ByteWriter local;
  for (const esn::RidgeAccumulator& acc : mine) PutAccumulator(local, acc);
  mine.clear();
  const auto start = StageClock::now();
  const std::vector<std::string> parts = world.GatherToRoot(local.data());
  std::vector<double> w_out(static_cast<std::size_t>(features) * classes);
  double seconds = 0.0;
  if (world.is_root()) {
    std::vector<std::optional<esn::RidgeAccumulator>> groups(esn::kLockstepGroups);
    for (int r = 0; r < world.size(); ++r) {
      ByteReader in(parts[static_cast<std::size_t>(r)]);
      for (int g : GroupsOfRank(r, world.size())) {
        groups[static_cast<std::size_t>(g)].emplace(
            GetAccumulator(in, reservoir.units(), classes, bias, options.xtx_precision));
      }
      NB_DEMAND(in.done());
    }
    // Group order, as one process merges.
    std::optional<esn::RidgeAccumulator> total = std::move(groups[0]);
    for (int g = 1; g < esn::kLockstepGroups; ++g) {
      total->Merge(*groups[static_cast<std::size_t>(g)]);
      groups[static_cast<std::size_t>(g)].reset();
    }
    NB_DEMAND(total.has_value() && total->samples() == steps);
    const auto solve_start = StageClock::now();
    const esn::RidgeReadout readout = esn::SolveRidge(*total, lambda);
    seconds = SecondsSince(solve_start);
    NB_DEMAND(readout.w_out().size() == static_cast<Eigen::Index>(w_out.size()));
    std::copy_n(readout.w_out().data(), w_out.size(), w_out.data());
  }
  world.Broadcast(w_out);
  Count(volume,
        world.is_root() ? TotalSize(parts) + w_out.size() * sizeof(double) * (world.size() - 1)
                        : local.data().size() + w_out.size() * sizeof(double),
        start);
  if (samples != nullptr) *samples = steps;
  if (solve_seconds != nullptr) *solve_seconds = seconds;
  return esn::RidgeReadout(reservoir.units(), bias,
                           Eigen::Map<const MatrixXd>(w_out.data(), features, classes));
}

std::vector<std::vector<int>> PredictLockstepOverRanks(const esn::Reservoir& reservoir,
                                                       const esn::RidgeReadout& readout,
                                                       std::span<const esn::SequenceRef> test,
                                                       const esn::LockstepOptions& options,
                                                       const Parallelism& parallelism,
                                                       const Communicator& world,
                                                       CommunicationVolume* volume) {
  const std::vector<int> mine = GroupsOfRank(world.rank(), world.size());
  std::vector<std::vector<int>> result =
      esn::PredictLockstep(reservoir, readout, test, options, parallelism, mine);
  const std::vector<std::vector<int>> groups = esn::LockstepGroups(test, options.batch_size);
  ByteWriter local;
  for (int g : mine) {
    for (int i : groups[static_cast<std::size_t>(g)]) {
      local.Put(result[i].data(), result[i].size());
    }
  }
  const auto start = StageClock::now();
  const std::vector<std::string> parts = world.AllGather(local.data());
  for (int r = 0; r < world.size(); ++r) {
    if (r == world.rank()) continue;
    ByteReader in(parts[static_cast<std::size_t>(r)]);
    for (int g : GroupsOfRank(r, world.size())) {
      for (int i : groups[static_cast<std::size_t>(g)]) in.Get(result[i].data(), result[i].size());
    }
    NB_DEMAND(in.done());
  }
  Count(volume, AllGatherBytes(world, parts, local.data()), start);
  return result;
}

void PutDecodedPredictions(ByteWriter& out, const esn::DecodedPredictions& d) {
  out.PutVector(d.arm_bmu);
  out.PutVector(d.hand_bmu);
  out.PutVector(d.squared_error);
  out.PutVector(d.snap_error);
  out.PutVector(d.support_arm_bmu);
  out.PutVector(d.support_hand_bmu);
  out.PutVector(d.support_snap_error);
}

esn::DecodedPredictions GetDecodedPredictions(ByteReader& in) {
  esn::DecodedPredictions d;
  d.arm_bmu = in.GetVector<int>();
  d.hand_bmu = in.GetVector<int>();
  d.squared_error = in.GetVector<double>();
  d.snap_error = in.GetVector<double>();
  d.support_arm_bmu = in.GetVector<int>();
  d.support_hand_bmu = in.GetVector<int>();
  d.support_snap_error = in.GetVector<double>();
  return d;
}

ReadoutsOverRanks TrainReadoutsOverRanks(const esn::Reservoir& reservoir,
                                         std::span<const esn::SequenceRef> train, int classes,
                                         bool bias, const esn::PredictionTargets& targets,
                                         const esn::LockstepOptions& options, double lambda,
                                         double prediction_lambda, const Parallelism& parallelism,
                                         const Communicator& world, CommunicationVolume* volume) {
  // Errors every rank sees alike, before any collective.
  NB_THROW_UNLESS(lambda >= 0.0, "readout.lambda: expected >= 0, got " << lambda);
  NB_THROW_UNLESS(prediction_lambda >= 0.0,
                  "prediction.lambda: expected >= 0, got " << prediction_lambda);
  const std::int64_t steps = esn::CountScoredSteps(train, options.warmup_steps);
  NB_THROW_UNLESS(steps > 0, "readout: no training samples were collected");
  const int units = reservoir.units();
  std::vector<esn::TrainingStatistics> mine =
      esn::CollectGroupTrainingStatistics(reservoir, train, classes, bias, targets, options,
                                          parallelism, GroupsOfRank(world.rank(), world.size()));
  // Each group: recognition's accumulator, then the prediction statistics' samples, sums
  // and tails.
  ByteWriter local;
  for (const esn::TrainingStatistics& stats : mine) {
    PutAccumulator(local, stats.phase);
    const esn::PredictionStatistics& p = stats.prediction;
    local.Put(p.samples());
    PutMatrix(local, p.cross());
    PutMatrix(local, p.side_gram());
    PutAccumulator(local, p.tail());
  }
  const int inputs = mine.empty() ? 0 : mine.front().prediction.inputs();
  const int outputs = mine.empty() ? 0 : mine.front().prediction.outputs();
  mine.clear();
  const auto start = StageClock::now();
  const std::vector<std::string> parts = world.GatherToRoot(local.data());
  ByteWriter solved;
  if (world.is_root()) {
    NB_DEMAND(outputs > 0);  // rank 0 always holds group 0
    std::vector<std::optional<esn::TrainingStatistics>> groups(esn::kLockstepGroups);
    for (int r = 0; r < world.size(); ++r) {
      ByteReader in(parts[static_cast<std::size_t>(r)]);
      for (int g : GroupsOfRank(r, world.size())) {
        esn::RidgeAccumulator phase =
            GetAccumulator(in, units, classes, bias, options.xtx_precision);
        const auto samples = in.Get<std::int64_t>();
        MatrixXd cross = GetMatrix<MatrixXd>(in);
        MatrixXd side = GetMatrix<MatrixXd>(in);
        esn::RidgeAccumulator tail = GetAccumulator(in, units, 1, bias, options.xtx_precision);
        groups[static_cast<std::size_t>(g)].emplace(esn::TrainingStatistics{
            std::move(phase),
            esn::PredictionStatistics::FromSums(units, inputs, outputs, bias, std::move(cross),
                                                std::move(side), std::move(tail), samples)});
      }
      NB_DEMAND(in.done());
    }
    // Group order, as one process merges.
    std::optional<esn::TrainingStatistics> total = std::move(groups[0]);
    for (int g = 1; g < esn::kLockstepGroups; ++g) {
      total->Merge(*groups[static_cast<std::size_t>(g)]);
      groups[static_cast<std::size_t>(g)].reset();
    }
    NB_DEMAND(total->phase.samples() == steps);
    esn::RidgeAccumulator equations = total->PredictionEquations();
    auto solve_start = StageClock::now();
    const esn::RidgeReadout phase = esn::SolveRidge(total->phase, lambda);
    const double phase_seconds = SecondsSince(solve_start);
    solve_start = StageClock::now();
    const esn::RidgeReadout prediction =
        esn::SolveRidgeExtended(equations, units, prediction_lambda);
    const double prediction_seconds = SecondsSince(solve_start);
    solved.Put(equations.samples());
    solved.Put(phase_seconds);
    solved.Put(prediction_seconds);
    PutMatrix(solved, phase.w_out());
    PutMatrix(solved, prediction.w_out());
  }
  std::string bytes = std::move(solved.data());
  world.Broadcast(&bytes);
  Count(volume,
        world.is_root() ? TotalSize(parts) + bytes.size() * (world.size() - 1)
                        : local.data().size() + bytes.size(),
        start);
  ByteReader in(bytes);
  const auto prediction_samples = in.Get<std::int64_t>();
  const auto phase_seconds = in.Get<double>();
  const auto prediction_seconds = in.Get<double>();
  MatrixXd phase_w_out = GetMatrix<MatrixXd>(in);
  MatrixXd prediction_w_out = GetMatrix<MatrixXd>(in);
  NB_DEMAND(in.done());
  const int readout_inputs = static_cast<int>(prediction_w_out.rows()) - units - (bias ? 1 : 0);
  return {esn::RidgeReadout(units, bias, std::move(phase_w_out)),
          esn::RidgeReadout(units, readout_inputs, bias, std::move(prediction_w_out)),
          steps,
          prediction_samples,
          phase_seconds,
          prediction_seconds};
}

std::vector<esn::DecodedPredictions> DecodeLockstepOverRanks(
    const esn::Reservoir& reservoir, const esn::PrimitivePredictor& predictor,
    std::span<const esn::SequenceRef> test, std::span<const esn::PredictionTruth> truth,
    const esn::LockstepOptions& options, const Parallelism& parallelism,
    const esn::RidgeReadout& phase_readout, std::vector<std::vector<int>>* phases,
    const esn::TransitionSupport* support, const Communicator& world, CommunicationVolume* volume) {
  const std::vector<int> mine = GroupsOfRank(world.rank(), world.size());
  std::vector<esn::DecodedPredictions> result =
      esn::DecodePrimitivesLockstep(reservoir, predictor, test, truth, options, parallelism,
                                    &phase_readout, phases, support, mine);
  const std::vector<std::vector<int>> groups = esn::LockstepGroups(test, options.batch_size);
  ByteWriter local;
  for (int g : mine) {
    for (int i : groups[static_cast<std::size_t>(g)]) {
      local.Put((*phases)[i].data(), (*phases)[i].size());
      PutDecodedPredictions(local, result[i]);
    }
  }
  const auto start = StageClock::now();
  const std::vector<std::string> parts = world.GatherToRoot(local.data());
  Count(volume, world.is_root() ? TotalSize(parts) - local.data().size() : local.data().size(),
        start);
  if (!world.is_root()) return result;
  for (int r = 1; r < world.size(); ++r) {
    ByteReader in(parts[static_cast<std::size_t>(r)]);
    for (int g : GroupsOfRank(r, world.size())) {
      for (int i : groups[static_cast<std::size_t>(g)]) {
        in.Get((*phases)[i].data(), (*phases)[i].size());
        result[i] = GetDecodedPredictions(in);
      }
    }
    NB_DEMAND(in.done());
  }
  return result;
}

}  // namespace nicobench::pipeline
