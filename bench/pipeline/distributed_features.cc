#include "bench/pipeline/distributed_features.h"

#include <algorithm>
#include <memory>
#include <string>
#include <type_traits>
#include <vector>

#include "bench/pipeline/distributed_som.h"
#include "bench/pipeline/stopwatch.h"
#include "core/common/check.h"
#include "core/distributed/byte_buffer.h"
#include "core/features/moments.h"

namespace nicobench::pipeline {
namespace {

void PutMoments(ByteWriter& out, const features::Moments& m) {
  out.Put(m.n);
  out.Put(static_cast<std::uint8_t>(m.finite));
  out.Put(m.mean.data(), static_cast<std::size_t>(m.mean.size()));
  out.Put(m.m.data(), static_cast<std::size_t>(m.m.size()));
  out.Put(m.min.data(), static_cast<std::size_t>(m.min.size()));
  out.Put(m.max.data(), static_cast<std::size_t>(m.max.size()));
}

features::Moments GetMoments(ByteReader& in, Eigen::Index d) {
  features::Moments m(d);
  m.n = in.Get<std::int64_t>();
  m.finite = in.Get<std::uint8_t>() != 0;
  in.Get(m.mean.data(), static_cast<std::size_t>(d));
  in.Get(m.m.data(), static_cast<std::size_t>(d * d));
  in.Get(m.min.data(), static_cast<std::size_t>(d));
  in.Get(m.max.data(), static_cast<std::size_t>(d));
  return m;
}

void PutWindows(ByteWriter& out, const windowing::Windows& w) {
  out.Put(static_cast<std::int64_t>(w.features.rows()));
  out.Put(static_cast<std::int64_t>(w.size()));
  out.Put(w.features.data(), static_cast<std::size_t>(w.features.size()));
  for (const auto* labels : {&w.trial, &w.start, &w.phase, &w.action, &w.grasp}) {
    out.Put(labels->data(), labels->size());
  }
}

// Appends the windows in `in` to `all` (features and labels).
void AppendWindows(ByteReader& in, windowing::Windows* all) {
  const auto rows = in.Get<std::int64_t>();
  const auto n = in.Get<std::int64_t>();
  NB_DEMAND(all->features.rows() == rows || all->size() == 0);
  const Eigen::Index before = all->size();
  all->features.conservativeResize(rows, before + n);
  in.Get(all->features.data() + before * rows, static_cast<std::size_t>(rows * n));
  for (auto* labels : {&all->trial, &all->start, &all->phase, &all->action, &all->grasp}) {
    labels->resize(static_cast<std::size_t>(before + n));
    in.Get(labels->data() + before, static_cast<std::size_t>(n));
  }
}

// Rank 0 counts every byte of a collective (all ranks' parts gathered, the broadcast sent to
// each other rank); another rank counts its own part.
void Count(CommunicationVolume* volume, const Communicator& world,
           const std::vector<std::string>& gathered, const std::string& local,
           std::size_t broadcast, StageClock::time_point start) {
  if (volume == nullptr) return;
  std::size_t bytes = local.size() + broadcast;
  if (world.is_root()) {
    bytes = broadcast * static_cast<std::size_t>(world.size() - 1);
    for (const std::string& part : gathered) bytes += part.size();
  }
  volume->bytes += static_cast<std::int64_t>(bytes);
  volume->seconds += SecondsSince(start);
}

}  // namespace

RankRows PlanRankRows(const DatasetHeader& header, int rank, int size) {
  const std::int64_t n = header.frame_count;
  const std::int64_t chunks = (n + features::kMomentChunkFrames - 1) / features::kMomentChunkFrames;
  const auto [c0, c1] = ContiguousRange(chunks, rank, size);
  RankRows plan;
  plan.begin = std::min(n, c0 * features::kMomentChunkFrames);
  plan.moments_end = std::min(n, c1 * features::kMomentChunkFrames);
  plan.read_end = plan.moments_end;
  const auto& trials = header.trials;
  const auto starts_before = [&](std::int64_t row) {
    return std::lower_bound(trials.begin(), trials.end(), row,
                            [](const TrialRecord& t, std::int64_t r) { return t.start < r; }) -
           trials.begin();
  };
  plan.first_trial = starts_before(plan.begin);
  plan.end_trial = starts_before(plan.moments_end);
  if (plan.end_trial > plan.first_trial) {
    const TrialRecord& last = trials[static_cast<std::size_t>(plan.end_trial - 1)];
    plan.read_end = std::max(plan.read_end, last.start + last.length);
  }
  return plan;
}

HeldDataset HoldDataset(const std::filesystem::path& path, const Communicator& world) {
  HeldDataset held;
  if (world.distributed()) {
    held.plan = PlanRankRows(ReadDatasetHeader(path), world.rank(), world.size());
    held.part = ReadDatasetRows(path, held.plan.begin, held.plan.read_end);
  } else {
    held.whole = ReadDataset(path);
  }
  return held;
}

FeatureAnalysis AnalyseFeaturesDistributed(const DatasetRows& part, const RankRows& plan,
                                           double tau, const Parallelism& parallelism,
                                           const Communicator& world,
                                           CommunicationVolume* volume) {
  NB_DEMAND(part.first_row == plan.begin && part.frames.rows() == plan.read_end - plan.begin);
  FeatureAnalysis analysis = FeatureCandidates(parallelism);
  const auto d = static_cast<Eigen::Index>(analysis.candidate_columns.size());
  const auto start = StageClock::now();
  const std::vector<features::Moments> chunks = features::ComputeChunkMoments(
      part.FrameColumns().leftCols(plan.moments_end - plan.begin), analysis.candidate_columns,
      parallelism, "correlation");
  ByteWriter local;
  local.Put(static_cast<std::int64_t>(chunks.size()));
  for (const features::Moments& m : chunks) PutMoments(local, m);

  // Rank 0 merges every chunk in chunk order (ranks hold consecutive chunks) and sends the
  // total back, so that every rank selects from the same bits.
  const auto comm_start = StageClock::now();
  const std::vector<std::string> parts = world.GatherToRoot(local.data());
  std::string total_bytes;
  if (world.is_root()) {
    std::vector<features::Moments> all;
    for (const std::string& bytes : parts) {
      ByteReader in(bytes);
      const auto count = in.Get<std::int64_t>();
      for (std::int64_t c = 0; c < count; ++c) all.push_back(GetMoments(in, d));
      NB_DEMAND(in.done());
    }
    const features::Moments total = features::MergeChunkMoments(all, d);
    NB_DEMAND(total.n == part.header.frame_count);
    ByteWriter out;
    PutMoments(out, total);
    total_bytes = std::move(out.data());
  }
  world.Broadcast(&total_bytes);
  Count(volume, world, parts, local.data(), total_bytes.size(), comm_start);
  ByteReader in(total_bytes);
  analysis.correlation = features::CorrelationFromMoments(GetMoments(in, d));
  analysis.correlation_seconds = SecondsSince(start);
  ClusterAndSelect(&analysis, tau);
  return analysis;
}

namespace {

// Communicator::AllGather, counted: rank 0 receives every part and sends them all (with
// their lengths) to each other rank.
std::vector<std::string> CountedAllGather(const Communicator& world, const std::string& local,
                                          CommunicationVolume* volume) {
  const auto start = StageClock::now();
  std::vector<std::string> parts = world.AllGather(local);
  std::size_t broadcast = 0;
  for (const std::string& part : parts) broadcast += part.size() + sizeof(std::uint64_t);
  Count(volume, world, world.is_root() ? parts : std::vector<std::string>{}, local, broadcast,
        start);
  return parts;
}

// Every rank's windows on every rank, in trial order, stratified and z-scored as one
// process does (for the online SOM).
SomInputs SomInputsOnEveryRank(const windowing::Windows& mine, const FeatureSets& sets,
                               const windowing::WindowParams& params, std::uint64_t seed,
                               const Communicator& world, CommunicationVolume* volume) {
  ByteWriter local;
  PutWindows(local, mine);
  const std::vector<std::string> parts = CountedAllGather(world, local.data(), volume);
  windowing::Windows all;
  all.width = params.width;
  all.stride = params.stride;
  for (const std::string& bytes : parts) {
    ByteReader in(bytes);
    AppendWindows(in, &all);
    NB_DEMAND(in.done());
  }
  return SomInputsFromWindows(std::move(all), sets, params, seed);
}

// This rank's part of the stratified windows: the stratification decided from every
// window's action, then each kept window sent to the rank whose part holds its position.
SomInputs SomInputsInParts(const windowing::Windows& mine, const FeatureSets& sets,
                           const windowing::WindowParams& params, std::uint64_t seed,
                           const Communicator& world, CommunicationVolume* volume) {
  ByteWriter local_actions;
  local_actions.Put(mine.action.data(), mine.action.size());
  const std::vector<std::string> action_parts =
      CountedAllGather(world, local_actions.data(), volume);
  std::vector<std::int32_t> actions;
  std::int64_t offset = 0;  // this rank's first window in the windows of all ranks
  for (int r = 0; r < world.size(); ++r) {
    if (r == world.rank()) offset = static_cast<std::int64_t>(actions.size());
    const std::string& bytes = action_parts[static_cast<std::size_t>(r)];
    const std::size_t n = bytes.size() / sizeof(std::int32_t);
    actions.resize(actions.size() + n);
    ByteReader in(bytes);
    in.Get(actions.data() + actions.size() - n, n);
    NB_DEMAND(in.done());
  }
  NB_THROW_UNLESS(!actions.empty(), "som inputs: expected at least one trial of "
                                        << params.width << " frames or more, got none");
  SomInputs inputs;
  inputs.windows_before_stratification = static_cast<Eigen::Index>(actions.size());
  for (std::int32_t a : actions) {
    if (static_cast<std::size_t>(a) >= inputs.windows_per_action.size()) {
      inputs.windows_per_action.resize(static_cast<std::size_t>(a) + 1, 0);
    }
    ++inputs.windows_per_action[a];
  }
  const std::vector<Eigen::Index> kept = windowing::StratifyByAction(actions, seed);
  const auto total = static_cast<std::int64_t>(kept.size());
  // Kept is ascending, so this rank's kept windows are the positions [lo, hi) of it.
  const auto position_of = [&](std::int64_t window) {
    return std::lower_bound(kept.begin(), kept.end(), window) - kept.begin();
  };
  const std::int64_t lo = position_of(offset);
  const std::int64_t hi = position_of(offset + mine.size());
  std::vector<std::string> to_each(static_cast<std::size_t>(world.size()));
  std::int64_t sent = 0;
  for (int r = 0; r < world.size(); ++r) {
    const auto [begin, end] = WindowPart(total, r, world.size());
    std::vector<Eigen::Index> indices;
    for (std::int64_t p = std::max(lo, begin); p < std::min(hi, end); ++p) {
      indices.push_back(kept[static_cast<std::size_t>(p)] - offset);
    }
    ByteWriter out;
    PutWindows(out, windowing::SelectWindows(mine, indices));
    to_each[static_cast<std::size_t>(r)] = out.data();
    if (r != world.rank()) sent += static_cast<std::int64_t>(out.data().size());
  }
  const auto comm_start = StageClock::now();
  const std::vector<std::string> received = world.Exchange(to_each);
  to_each.clear();
  inputs.windows.width = params.width;
  inputs.windows.stride = params.stride;
  std::int64_t got = 0;
  for (int r = 0; r < world.size(); ++r) {
    const std::string& bytes = received[static_cast<std::size_t>(r)];
    if (r != world.rank()) got += static_cast<std::int64_t>(bytes.size());
    ByteReader in(bytes);
    AppendWindows(in, &inputs.windows);
    NB_DEMAND(in.done());
  }
  if (volume != nullptr) {
    volume->bytes += sent + got;
    volume->seconds += SecondsSince(comm_start);
  }
  const auto [first, end] = WindowPart(total, world.rank(), world.size());
  NB_DEMAND(inputs.windows.size() == end - first);
  inputs.share = std::make_shared<RankShare>(world, first, total);
  inputs.stratified_per_action.assign(inputs.windows_per_action.size(), 0);
  for (std::int32_t a : inputs.windows.action) ++inputs.stratified_per_action[a];
  inputs.share->SumCounts(inputs.stratified_per_action);
  StandardizeSomInputs(sets, &inputs);
  return inputs;
}

}  // namespace

SomInputs PrepareSomInputsDistributed(const DatasetRows& part, const RankRows& plan,
                                      const FeatureSets& sets,
                                      const windowing::WindowParams& params, std::uint64_t seed,
                                      const Parallelism& parallelism, const Communicator& world,
                                      CommunicationVolume* volume, SomInputsHeld held) {
  static_assert(std::is_same_v<Eigen::VectorXi::Scalar, std::int32_t>);
  const std::span<const std::int32_t> phases(part.phases.data(),
                                             static_cast<std::size_t>(part.phases.size()));
  const std::span<const TrialRecord> trials(
      part.header.trials.data() + plan.first_trial,
      static_cast<std::size_t>(plan.end_trial - plan.first_trial));
  const windowing::Windows mine =
      WindowTrials(part.FrameColumns(), phases, part.first_row, trials,
                   static_cast<std::int32_t>(plan.first_trial), sets, params, parallelism);
  return held == SomInputsHeld::kEveryRank
             ? SomInputsOnEveryRank(mine, sets, params, seed, world, volume)
             : SomInputsInParts(mine, sets, params, seed, world, volume);
}

FeatureArtifacts RunFeatureStageDistributed(const DatasetRows& part, const RankRows& plan,
                                            const FeatureStageConfig& config,
                                            const Parallelism& parallelism,
                                            const Communicator& world, CommunicationVolume* volume,
                                            SomInputsHeld held) {
  FeatureArtifacts out;
  out.config = config;
  out.analysis =
      AnalyseFeaturesDistributed(part, plan, config.tau, parallelism, world, volume);
  out.sets = config.selection == FeatureSelectionMode::kPaper ? PaperFeatureSets(config.tau)
                                                              : FeatureSetsOf(out.analysis);
  out.som_inputs = PrepareSomInputsDistributed(part, plan, out.sets, config.windows, config.seed,
                                               parallelism, world, volume, held);
  return out;
}

}  // namespace nicobench::pipeline
