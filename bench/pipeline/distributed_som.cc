#include "bench/pipeline/distributed_som.h"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "bench/pipeline/stopwatch.h"
#include "core/common/check.h"
#include "core/distributed/byte_buffer.h"
#include "datasets/som_file.h"

namespace nicobench::pipeline {

static_assert(kWindowPartUnit % som::kBmuBlockSamples == 0,
              "a part must start on a BMU block of one process");

std::pair<std::int64_t, std::int64_t> WindowPart(std::int64_t total, int rank, int size) {
  const std::int64_t units = (total + kWindowPartUnit - 1) / kWindowPartUnit;
  const auto [u0, u1] = ContiguousRange(units, rank, size);
  return {std::min(total, u0 * kWindowPartUnit), std::min(total, u1 * kWindowPartUnit)};
}

void RankShare::InOrder(std::span<double> state,
                        const std::function<void(std::span<double>)>& step) const {
  const auto start = StageClock::now();
  double in_step = 0.0;
  world_.InRankOrder(state, [&](std::span<double> s) {
    const auto step_start = StageClock::now();
    step(s);
    in_step = SecondsSince(step_start);
  });
  const int messages = (world_.rank() > 0) + (world_.rank() + 1 < world_.size()) + 1;
  folds_.bytes += static_cast<std::int64_t>(state.size() * sizeof(double)) * messages;
  folds_.seconds += SecondsSince(start) - in_step;
}

CommunicationVolume FoldVolumeOf(const SequenceShare* share) {
  const auto* ranks = dynamic_cast<const RankShare*>(share);
  return ranks != nullptr ? ranks->folds() : CommunicationVolume{};
}

void WriteSomOutputsOverRanks(const SomStageResult& result, const SomInputs& inputs,
                              const FeatureSets& sets, const SomStageOptions& options,
                              const nlohmann::json& provenance, const std::filesystem::path& dir,
                              const Communicator& world, CommunicationVolume* volume) {
  if (!inputs.share) {
    if (world.is_root()) WriteSomOutputs(result, inputs, sets, options, provenance, dir);
    return;
  }
  const windowing::Windows& w = inputs.windows;
  ByteWriter local;
  local.Put(static_cast<std::int64_t>(w.size()));
  local.Put(inputs.arm.data(), static_cast<std::size_t>(inputs.arm.size()));
  local.Put(inputs.hand.data(), static_cast<std::size_t>(inputs.hand.size()));
  for (const auto* labels : {&w.trial, &w.start, &w.phase, &w.action, &w.grasp}) {
    local.Put(labels->data(), labels->size());
  }
  std::optional<datasets::SomFileWriter> writer;
  if (world.is_root()) {
    writer.emplace(dir / "som.h5", StoredMapsWithoutWindows(result, inputs, sets),
                   inputs.total_windows());
  }
  const auto start = StageClock::now();
  std::int64_t bytes = 0;
  world.StreamToRoot(local.data(), [&](int rank, const std::string& part) {
    if (rank != 0) bytes += static_cast<std::int64_t>(part.size());
    ByteReader in(part);
    const auto m = in.Get<std::int64_t>();
    MatrixXf arm(inputs.arm.rows(), m), hand(inputs.hand.rows(), m);
    in.Get(arm.data(), static_cast<std::size_t>(arm.size()));
    in.Get(hand.data(), static_cast<std::size_t>(hand.size()));
    std::vector<std::int32_t> labels[5];
    for (auto& l : labels) {
      l.resize(static_cast<std::size_t>(m));
      in.Get(l.data(), l.size());
    }
    NB_DEMAND(in.done());
    const datasets::SomWindowLabels both{labels[0], labels[1], labels[2], labels[3], labels[4]};
    const MatrixXf windows[] = {std::move(arm), std::move(hand)};
    const datasets::SomWindowLabels per_map[] = {both, both};
    writer->Append(windows, per_map);
  });
  if (volume != nullptr) {
    volume->bytes += world.is_root() ? bytes : static_cast<std::int64_t>(local.data().size());
    volume->seconds += SecondsSince(start);
  }
  if (world.is_root()) {
    writer->Commit();
    WriteSomJson(result, inputs, sets, options, provenance, dir);
  }
}

}  // namespace nicobench::pipeline
