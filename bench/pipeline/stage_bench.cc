#include "bench/pipeline/stage_bench.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/esn_stage.h"
#include "bench/pipeline/feature_stage.h"
#include "core/common/check.h"
#include "core/common/parallelism.h"
#include "core/esn/esn_inputs.h"
#include "core/esn/reservoir.h"
#include "core/esn/ridge_readout.h"
#include "core/esn/state_collection.h"
#include "core/features/correlation.h"
#include "core/som/bmu_search.h"
#include "core/som/som_config.h"
#include "core/som/som_trainer.h"
#include "datasets/schema.h"
#include "sim/generator/generator.h"
#include "sim/model/robot_model.h"
#include "sim/render/egl_context.h"
#include "sim/render/robot_scene.h"
#include "sim/render/trial_snapshots.h"

namespace nicobench::pipeline {

namespace {

// Enough trials that the fork of a process holding the dataset and the last trial's tail
// do not dominate the 2-worker time (14 trials gave 1.56x where the full run gives 1.89x).
constexpr int kGenerateTrials = 56;
constexpr int kRidgeUnits = 1000;
constexpr int kRidgeTrials = 64;
constexpr int kSnapshotFrames = 30;
constexpr int kSnapshotWidth = 640;
constexpr int kSnapshotHeight = 480;

double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::vector<std::string> SplitList(const std::string& list) {
  std::vector<std::string> items;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) {
    item.erase(0, item.find_first_not_of(" \t"));
    item.erase(item.find_last_not_of(" \t") + 1);
    if (!item.empty()) items.push_back(item);
  }
  return items;
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ",") + n;
  return text;
}

bool Wants(const StageBenchOptions& o, const std::string& stage) {
  return std::find(o.stages.begin(), o.stages.end(), stage) != o.stages.end();
}

// One timed call: returns the work it did (in the stage's unit times seconds), and writes
// the seconds that count into *seconds (a stage may time only part of the call).
using TimedCall = std::function<double(const Parallelism&, double* seconds)>;

// Shared inputs, prepared once with all threads and never timed.
struct BenchData {
  std::optional<SomInputs> som_inputs;
  std::optional<som::SomMap> arm_map;  // A-SOM for som_bmu and the ESN
  std::optional<som::SomMap> hand_map;
  std::vector<esn::RawTrialSteps> esn_trials;
  std::optional<esn::RidgeAccumulator> ridge_statistics;
};

esn::SomCodebook Codebook(const som::SomMap& map, const windowing::Standardizer& z) {
  esn::SomCodebook c;
  c.codebook = map.codebook();
  c.mean = z.mean().cast<float>();
  c.stddev = z.stddev().cast<float>();
  return c;
}

EsnGrid BenchEsnGrid(std::uint64_t seed) {
  EsnGrid grid;
  grid.description = "nicobench bench: one run (R5, ctx-no)";
  grid.seed = seed;
  grid.contexts = {esn::Context::kNone};
  EsnRunSpec run;
  run.name = "R5";
  run.reservoir.units = 300;
  run.reservoir.spectral_radius = 0.99;
  run.reservoir.leak = 0.5;
  run.reservoir.seed = seed;
  run.lambda = 1e-4;
  grid.runs = {run};
  grid.single_trial_run = "R5";
  return grid;
}

}  // namespace

const std::vector<std::string>& BenchStageNames() {
  static const std::vector<std::string> names = {"generate", "correlation", "som",      "som_bmu",
                                                 "esn",      "ridge",       "snapshots"};
  return names;
}

std::vector<std::string> ParseBenchStages(const std::string& list, const std::string& option) {
  const std::vector<std::string>& known = BenchStageNames();
  std::vector<std::string> stages;
  for (const std::string& item : SplitList(list)) {
    NB_THROW_UNLESS(
        std::find(known.begin(), known.end(), item) != known.end(),
        option << ": expected stages from " << JoinNames(known) << ", got '" << item << "'");
    if (std::find(stages.begin(), stages.end(), item) == stages.end()) stages.push_back(item);
  }
  NB_THROW_UNLESS(!stages.empty(), option << ": expected at least one of " << JoinNames(known)
                                          << ", got '" << list << "'");
  // Run order is the documented one, whatever order the list gives.
  std::vector<std::string> ordered;
  for (const std::string& name : known) {
    if (std::find(stages.begin(), stages.end(), name) != stages.end()) ordered.push_back(name);
  }
  return ordered;
}

std::vector<int> ParseThreadsList(const std::string& list, const std::string& option) {
  std::vector<int> threads;
  for (const std::string& item : SplitList(list)) {
    int value = 0;
    char rest = 0;
    NB_THROW_UNLESS(
        std::sscanf(item.c_str(), "%d%c", &value, &rest) == 1 && value >= 1 && value <= 1024,
        option << ": expected comma-separated thread counts in 1..1024 (e.g. 1,2), got '" << item
               << "'");
    if (std::find(threads.begin(), threads.end(), value) == threads.end()) threads.push_back(value);
  }
  NB_THROW_UNLESS(!threads.empty(), option
                                        << ": expected at least one thread count (e.g. 1,2), got '"
                                        << list << "'");
  return threads;
}

double Median(std::vector<double> values) {
  NB_DEMAND(!values.empty());
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

double RidgeSolveFlops(double n, double c) { return n * n * n / 3.0 + 2.0 * n * n * c; }

StageBenchResult RunStageBench(const Dataset& dataset, const StageBenchOptions& options) {
  NB_THROW_UNLESS(options.repetitions >= 1,
                  "--repetitions: expected at least 1, got " << options.repetitions);
  NB_THROW_UNLESS(!options.threads_list.empty(), "--threads-list: expected at least one count");
  NB_THROW_UNLESS(options.som_epochs >= 1,
                  "som epochs: expected at least 1, got " << options.som_epochs);
  for (const std::string& stage : options.stages) ParseBenchStages(stage, "--stages");
  NB_THROW_UNLESS(dataset.frames.rows() >= 2,
                  "dataset: expected at least 2 frames, got " << dataset.frames.rows());

  StageBenchResult result;
  const Parallelism all(
      *std::max_element(options.threads_list.begin(), options.threads_list.end()));
  const auto setup_start = std::chrono::steady_clock::now();
  const auto frames = dataset.FrameColumns();
  const std::vector<int> candidates = Stage1Candidates();

  // Setup: feature selection and windows (som, som_bmu, esn, ridge).
  BenchData data;
  const bool needs_som_inputs = Wants(options, "som") || Wants(options, "som_bmu") ||
                                Wants(options, "esn") || Wants(options, "ridge");
  if (needs_som_inputs) {
    const FeatureAnalysis analysis = AnalyseFeatures(frames, 0.7, all);
    FeatureSets sets;
    sets.tau = analysis.selection.tau;
    sets.arm_columns = analysis.ArmColumns();
    sets.hand_columns = analysis.HandColumns();
    for (int i : analysis.selection.arm) sets.arm_names.push_back(analysis.candidate_names[i]);
    for (int i : analysis.selection.hand) sets.hand_names.push_back(analysis.candidate_names[i]);
    data.som_inputs = PrepareSomInputs(dataset, sets, windowing::WindowParams{}, options.seed, all);
    if (Wants(options, "som_bmu") || Wants(options, "esn")) {
      som::SomConfig arm = som::DefaultSomConfig(35, 35);
      arm.epochs = options.som_epochs;
      arm.seed = options.seed;
      arm.record_history = false;
      data.arm_map = som::TrainSom(data.som_inputs->arm, arm, all).map;
    }
    if (Wants(options, "esn") || Wants(options, "ridge")) {
      data.esn_trials =
          ExtractDatasetTrialSteps(dataset, LayoutOfFeatureSets(sets), esn::kDefaultStride);
    }
    if (Wants(options, "esn")) {
      som::SomConfig hand = som::DefaultSomConfig(18, 18);
      hand.epochs = options.som_epochs;
      hand.seed = options.seed;
      hand.record_history = false;
      data.hand_map = som::TrainSom(data.som_inputs->hand, hand, all).map;
    }
    if (Wants(options, "ridge")) {
      // X^T X of an N = 1000 reservoir driven by raw arm features: real states, and the
      // solve's cost depends only on N and C.
      esn::ReservoirConfig config;
      config.units = kRidgeUnits;
      config.spectral_radius = 0.9;
      config.leak = 0.1;
      config.seed = options.seed;
      const int dims = static_cast<int>(data.som_inputs->arm.rows());
      const esn::Reservoir reservoir = esn::Reservoir::Create(config, dims);
      std::vector<MatrixXf> inputs;
      std::vector<std::vector<int>> labels;
      const std::size_t count = std::min<std::size_t>(data.esn_trials.size(), kRidgeTrials);
      for (std::size_t i = 0; i < count; ++i) {
        inputs.push_back(data.esn_trials[i].arm);
        labels.push_back(data.esn_trials[i].phase);
      }
      std::vector<esn::SequenceRef> refs;
      for (std::size_t i = 0; i < count; ++i) refs.push_back({&inputs[i], &labels[i]});
      data.ridge_statistics = esn::CollectRidgeStatistics(
          reservoir, refs, esn::kPhaseCount, /*bias=*/true, esn::LockstepOptions{}, all);
      data.ridge_statistics->Flush();
      NB_THROW_UNLESS(data.ridge_statistics->samples() > 0,
                      "dataset: expected trials longer than the ESN warm-up for the ridge stage");
    }
  }
  result.setup_seconds = SecondsSince(setup_start);
  if (options.show_progress) {
    std::cerr << "bench: setup " << result.setup_seconds << " s\n";
  }

  struct StageSpec {
    std::string name;
    std::string unit;
    TimedCall call;
  };
  std::vector<StageSpec> specs;

  // generate: 56 trials (8 of every action, 4 of every object) into a scratch file.
  const std::filesystem::path scratch =
      std::filesystem::temp_directory_path() /
      ("nicobench_bench_generate_" + std::to_string(getpid()) + ".h5");
  specs.push_back({"generate", "frames/s", [&](const Parallelism& p, double* seconds) {
                     sim::GenerateOptions generate;
                     generate.trials = kGenerateTrials;
                     generate.seed = options.seed;
                     generate.workers = p.num_threads();
                     generate.progress = false;
                     const sim::GenerationStats stats =
                         sim::GenerateDataset(sim::DefaultRobotModel(), generate, scratch);
                     std::filesystem::remove(scratch);
                     *seconds = stats.wall_seconds;
                     NB_DEMAND(stats.trials == kGenerateTrials);
                     return static_cast<double>(stats.frames);
                   }});
  // correlation: bytes of the candidate float rows read.
  specs.push_back({"correlation", "GB/s", [&](const Parallelism& p, double* seconds) {
                     const auto start = std::chrono::steady_clock::now();
                     const features::CorrelationResult r =
                         features::PearsonCorrelation(frames, candidates, p);
                     *seconds = SecondsSince(start);
                     NB_DEMAND(r.frames == frames.cols());
                     return static_cast<double>(candidates.size()) *
                            static_cast<double>(frames.cols()) * sizeof(float) / 1e9;
                   }});
  specs.push_back({"som", "samples/s", [&](const Parallelism& p, double* seconds) {
                     som::SomConfig config = som::DefaultSomConfig(35, 35);
                     config.epochs = options.som_epochs;
                     config.seed = options.seed;
                     config.record_history = false;
                     const auto start = std::chrono::steady_clock::now();
                     const som::TrainedSom trained = som::TrainSom(data.som_inputs->arm, config, p);
                     *seconds = SecondsSince(start);
                     NB_DEMAND(trained.map.codebook().cols() == 35 * 35);
                     return static_cast<double>(data.som_inputs->arm.cols()) * config.epochs;
                   }});
  specs.push_back({"som_bmu", "samples/s", [&](const Parallelism& p, double* seconds) {
                     const auto start = std::chrono::steady_clock::now();
                     const som::BmuResult bmus =
                         som::FindBmus(*data.arm_map, data.som_inputs->arm, p);
                     *seconds = SecondsSince(start);
                     NB_DEMAND(bmus.bmu.size() == data.som_inputs->arm.cols());
                     return static_cast<double>(data.som_inputs->arm.cols());
                   }});
  specs.push_back({"esn", "steps/s", [&](const Parallelism& p, double* seconds) {
                     const EsnStageResult r =
                         RunEsnStage(data.esn_trials,
                                     Codebook(*data.arm_map, *data.som_inputs->arm_standardizer),
                                     Codebook(*data.hand_map, *data.som_inputs->hand_standardizer),
                                     BenchEsnGrid(options.seed), p, /*show_progress=*/false);
                     NB_DEMAND(r.runs.size() == 1);
                     *seconds = r.runs[0].seconds_train;
                     return static_cast<double>(r.runs[0].train_steps);
                   }});
  specs.push_back({"ridge", "GFLOP/s", [&](const Parallelism&, double* seconds) {
                     // The solve flushes its argument: time it on a copy.
                     esn::RidgeAccumulator statistics = *data.ridge_statistics;
                     const auto start = std::chrono::steady_clock::now();
                     const esn::RidgeReadout readout = esn::SolveRidge(statistics, 1e-4);
                     *seconds = SecondsSince(start);
                     NB_DEMAND(readout.w_out().allFinite());
                     return RidgeSolveFlops(statistics.features(), esn::kPhaseCount) / 1e9;
                   }});

  // Created when the stage starts (after the generator has forked its workers).
  std::unique_ptr<render::EglContext> egl;
  std::unique_ptr<render::TrialSnapshots> snapshots;
  specs.push_back({"snapshots", "frames/s", [&](const Parallelism&, double* seconds) {
                     const render::Camera camera =
                         render::WorkspaceCamera(sim::DefaultRobotModel(), "front");
                     // 30 consecutive frames, continuing into the next trials if needed.
                     std::int64_t position = 0;
                     int frame = 0;
                     const auto start = std::chrono::steady_clock::now();
                     for (int k = 0; k < kSnapshotFrames; ++k) {
                       while (frame >= dataset.header.trials[position].length) {
                         frame = 0;
                         position = (position + 1) % dataset.header.trial_count();
                       }
                       const render::Image image =
                           snapshots->RenderFrame(dataset, position, frame++, camera);
                       NB_DEMAND(image.width == kSnapshotWidth);
                     }
                     *seconds = SecondsSince(start);
                     return static_cast<double>(kSnapshotFrames);
                   }});

  for (const StageSpec& spec : specs) {
    if (!Wants(options, spec.name)) continue;
    if (spec.name == "snapshots") {
      try {
        egl = std::make_unique<render::EglContext>();
        snapshots = std::make_unique<render::TrialSnapshots>(
            *egl, sim::DefaultRobotModel(),
            render::RenderOptions{.width = kSnapshotWidth, .height = kSnapshotHeight});
      } catch (const render::EglUnavailableError& e) {
        result.skipped["snapshots"] = e.what();
        continue;
      }
    }
    // Process-wide renderer threads: measured once.
    const std::vector<int> threads_list =
        spec.name == "snapshots" ? std::vector<int>{1} : options.threads_list;
    for (const int threads : threads_list) {
      const Parallelism parallelism(threads);
      StageMeasurement m;
      m.stage = spec.name;
      m.unit = spec.unit;
      m.threads = threads;
      double seconds = 0.0;
      spec.call(parallelism, &seconds);  // warm-up
      for (int r = 0; r < options.repetitions; ++r) {
        const double work = spec.call(parallelism, &seconds);
        NB_DEMAND(seconds > 0.0);
        m.seconds.push_back(seconds);
        m.values.push_back(work / seconds);
      }
      m.value = Median(m.values);
      if (options.show_progress) {
        std::cerr << "bench: " << m.stage << " at " << threads << " thread"
                  << (threads == 1 ? "" : "s") << ": " << m.value << " " << m.unit << " (median of "
                  << options.repetitions << ", " << Median(m.seconds) << " s each)\n";
      }
      result.throughput.push_back(std::move(m));
    }
  }

  // Speed-ups: value at 2 threads / value at 1 thread, where both were measured.
  for (const StageMeasurement& two : result.throughput) {
    if (two.threads != 2) continue;
    for (const StageMeasurement& one : result.throughput) {
      if (one.stage == two.stage && one.threads == 1 && one.value > 0.0) {
        result.scaling[two.stage] = two.value / one.value;
      }
    }
  }
  return result;
}

nlohmann::json ThroughputToJson(const StageBenchResult& result) {
  nlohmann::json entries = nlohmann::json::array();
  for (const StageMeasurement& m : result.throughput) {
    entries.push_back({{"stage", m.stage},
                       {"threads", m.threads},
                       {"unit", m.unit},
                       {"value", m.value},
                       {"repetitions", static_cast<int>(m.values.size())},
                       {"values", m.values},
                       {"seconds", m.seconds}});
  }
  return entries;
}

nlohmann::json ScalingToJson(const StageBenchResult& result) {
  nlohmann::json scaling = nlohmann::json::object();
  for (const auto& [stage, value] : result.scaling) scaling[stage] = value;
  return scaling;
}

std::string StageBenchTable(const StageBenchResult& result, const std::vector<int>& threads_list) {
  std::ostringstream out;
  char cell[64];
  std::snprintf(cell, sizeof(cell), "%-12s %-10s", "stage", "unit");
  out << cell;
  for (const int t : threads_list) {
    std::snprintf(cell, sizeof(cell), " %12s",
                  (std::to_string(t) + (t == 1 ? " thread" : " threads")).c_str());
    out << cell;
  }
  out << "   speed-up\n";
  std::vector<std::string> stages;
  for (const StageMeasurement& m : result.throughput) {
    if (std::find(stages.begin(), stages.end(), m.stage) == stages.end()) stages.push_back(m.stage);
  }
  for (const std::string& stage : stages) {
    std::string unit;
    for (const StageMeasurement& m : result.throughput) {
      if (m.stage == stage) unit = m.unit;
    }
    std::snprintf(cell, sizeof(cell), "%-12s %-10s", stage.c_str(), unit.c_str());
    out << cell;
    for (const int t : threads_list) {
      const StageMeasurement* found = nullptr;
      for (const StageMeasurement& m : result.throughput) {
        if (m.stage == stage && m.threads == t) found = &m;
      }
      if (found != nullptr) {
        std::snprintf(cell, sizeof(cell), " %12.4g", found->value);
      } else {
        std::snprintf(cell, sizeof(cell), " %12s", "-");
      }
      out << cell;
    }
    const auto s = result.scaling.find(stage);
    if (s != result.scaling.end()) {
      std::snprintf(cell, sizeof(cell), "   %7.2fx", s->second);
    } else {
      std::snprintf(cell, sizeof(cell), "   %8s", "-");
    }
    out << cell << "\n";
  }
  for (const auto& [stage, why] : result.skipped) out << stage << ": skipped (" << why << ")\n";
  return out.str();
}

}  // namespace nicobench::pipeline
