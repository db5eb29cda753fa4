#include "bench/pipeline/reproduce_config.h"

#include "bench/pipeline/feature_stage.h"

#include <fstream>
#include <sstream>

#include "bench/pipeline/config_reader.h"
#include "core/common/check.h"
#include "core/common/input_file.h"
#include "core/esn/context.h"

namespace nicobench::pipeline {

namespace {

nlohmann::json GridJson(const SomGridSpec& grid) {
  return {{"rows", grid.rows}, {"cols", grid.cols}};
}

SomGridSpec ReadGrid(ConfigNode node, const SomGridSpec& fallback) {
  SomGridSpec grid;
  grid.rows = static_cast<int>(node.Int("rows", fallback.rows, 1, limits::kMaxGridSide));
  grid.cols = static_cast<int>(node.Int("cols", fallback.cols, 1, limits::kMaxGridSide));
  node.RejectUnknownKeys();
  return grid;
}

std::vector<SomGridSpec> ReadGridList(const nlohmann::json& list, const ConfigNode& parent,
                                      const std::string& key) {
  NB_THROW_UNLESS(list.is_array() && !list.empty(),
                  parent.source() << ": " << parent.KeyPath(key)
                                  << ": expected a non-empty array of {rows, cols}");
  std::vector<SomGridSpec> grids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    ConfigNode item(list[i], parent.source(), parent.KeyPath(key) + "[" + std::to_string(i) + "]");
    grids.push_back(ReadGrid(item, SomGridSpec{0, 0}));
    NB_THROW_UNLESS(grids.back().rows > 0 && grids.back().cols > 0,
                    parent.source()
                        << ": " << parent.KeyPath(key) << "[" << i << "]: expected rows and cols");
  }
  return grids;
}

std::vector<std::string> ReadNameList(ConfigNode& parent, const std::string& key,
                                      const std::vector<std::string>& fallback) {
  if (!parent.Has(key)) return fallback;
  const nlohmann::json& list = parent.Raw(key);
  bool strings = list.is_array() && !list.empty();
  for (const nlohmann::json& item : list) strings = strings && item.is_string();
  NB_THROW_UNLESS(strings, parent.source() << ": " << parent.KeyPath(key)
                                           << ": expected a non-empty array of names, got "
                                           << list.dump());
  return list.get<std::vector<std::string>>();
}

}  // namespace

nlohmann::json ReproduceConfig::ToJson() const {
  nlohmann::json search = nlohmann::json::array();
  for (const SomGridSpec& g : arm_grid_search) search.push_back(GridJson(g));
  return {
      {"preset", preset},
      {"trials", trials},
      {"seed", seed},
      {"features", {{"tau", tau}, {"selection", feature_selection}}},
      {"windows", {{"length", window_length}, {"stride", window_stride}}},
      {"som",
       {{"arm", GridJson(arm_grid)},
        {"hand", GridJson(hand_grid)},
        {"epochs", som_epochs},
        {"arm_grid_search", search}}},
      {"esn", {{"grid", esn_grid.string()}}},
      {"prediction",
       {{"enabled", prediction},
        {"runs", prediction_runs},
        {"contexts", prediction_contexts},
        {"horizon", prediction_horizon},
        {"imagine_prefix", imagine_prefix}}},
      {"snapshots",
       {{"enabled", snapshots},
        {"camera", snapshot_camera},
        {"width", snapshot_width},
        {"height", snapshot_height}}},
      {"throughput",
       {{"enabled", bench},
        {"repetitions", bench_repetitions},
        {"warmup", bench_warmup},
        {"generate_trials", bench_generate_trials},
        {"generate_repetitions", bench_generate_repetitions},
        {"machine_peaks", bench_peaks},
        {"slice_trials", bench_slice_trials}}},
      {"simulator", sim::SimulatorOptionsToJson(simulator)},
  };
}

ReproduceConfig PresetConfig(const std::string& name) {
  ReproduceConfig config;
  if (name == "paper") return config;
  NB_THROW_UNLESS(name == "small", "preset: expected 'paper' or 'small', got '" << name << "'");
  // A few minutes end to end: enough trials for every action, object and grasp, smaller
  // maps, and the reduced ESN grid.
  config.preset = "small";
  config.trials = 280;
  config.arm_grid = {20, 20};
  config.hand_grid = {12, 12};
  config.arm_grid_search = {{15, 15}, {20, 20}};
  config.esn_grid = "bench/configs/esn_grid_small.json";
  config.prediction_runs = {"R1", "R5"};  // the small grid's runs
  config.snapshot_width = 240;
  config.snapshot_height = 180;
  config.bench_repetitions = 1;
  return config;
}

ReproduceConfig ParseReproduceConfig(const std::string& text, const std::string& source) {
  ConfigNode root = ConfigNode::Parse(text, source);
  ReproduceConfig config = PresetConfig(root.String("preset", "paper"));
  config.trials = static_cast<int>(root.Int("trials", config.trials, limits::kMinReproduceTrials, limits::kMaxTrials));
  config.seed = static_cast<std::uint64_t>(
      root.Int("seed", static_cast<long long>(config.seed), 0, limits::kMaxSeed));

  ConfigNode features = root.Object("features");
  config.tau = features.PositiveDouble("tau", config.tau, 0.0, limits::kMaxTau);
  config.feature_selection = features.String("selection", config.feature_selection);
  ParseFeatureSelectionMode(config.feature_selection, source + ": features.selection");
  features.RejectUnknownKeys();

  ConfigNode windows = root.Object("windows");
  config.window_length = static_cast<int>(windows.Int("length", config.window_length, 1, limits::kMaxWindow));
  config.window_stride = static_cast<int>(windows.Int("stride", config.window_stride, 1, limits::kMaxWindow));
  windows.RejectUnknownKeys();

  ConfigNode som = root.Object("som");
  config.arm_grid = ReadGrid(som.Object("arm"), config.arm_grid);
  config.hand_grid = ReadGrid(som.Object("hand"), config.hand_grid);
  config.som_epochs = static_cast<int>(som.Int("epochs", config.som_epochs, 1, limits::kMaxEpochs));
  if (som.Has("arm_grid_search")) {
    config.arm_grid_search = ReadGridList(som.Raw("arm_grid_search"), som, "arm_grid_search");
  }
  som.RejectUnknownKeys();

  ConfigNode esn = root.Object("esn");
  config.esn_grid = esn.String("grid", config.esn_grid.string());
  esn.RejectUnknownKeys();

  ConfigNode prediction = root.Object("prediction");
  config.prediction = prediction.Bool("enabled", config.prediction);
  config.prediction_runs = ReadNameList(prediction, "runs", config.prediction_runs);
  config.prediction_contexts = ReadNameList(prediction, "contexts", config.prediction_contexts);
  for (const std::string& name : config.prediction_contexts) {
    esn::ParseContext(name, source + ": " + prediction.KeyPath("contexts"));
  }
  config.prediction_horizon = static_cast<int>(
      prediction.Int("horizon", config.prediction_horizon, 1, limits::kMaxHorizon));
  config.imagine_prefix = static_cast<int>(
      prediction.Int("imagine_prefix", config.imagine_prefix, 0, limits::kMaxImaginePrefix));
  prediction.RejectUnknownKeys();

  ConfigNode snapshots = root.Object("snapshots");
  config.snapshots = snapshots.Bool("enabled", config.snapshots);
  config.snapshot_camera = snapshots.String("camera", config.snapshot_camera);
  config.snapshot_width = static_cast<int>(snapshots.Int("width", config.snapshot_width, limits::kMinImageSide, limits::kMaxImageSide));
  config.snapshot_height =
      static_cast<int>(snapshots.Int("height", config.snapshot_height, limits::kMinImageSide,
                                  limits::kMaxImageSide));
  snapshots.RejectUnknownKeys();

  ConfigNode throughput = root.Object("throughput");
  config.bench = throughput.Bool("enabled", config.bench);
  config.bench_repetitions =
      static_cast<int>(throughput.Int("repetitions", config.bench_repetitions, 1, limits::kMaxRepetitions));
  config.bench_warmup = throughput.Bool("warmup", config.bench_warmup);
  config.bench_generate_trials = static_cast<int>(
      throughput.Int("generate_trials", config.bench_generate_trials, 14, limits::kMaxTrials));
  config.bench_generate_repetitions = static_cast<int>(throughput.Int(
      "generate_repetitions", config.bench_generate_repetitions, 0, limits::kMaxRepetitions));
  config.bench_peaks = throughput.Bool("machine_peaks", config.bench_peaks);
  config.bench_slice_trials = static_cast<int>(
      throughput.Int("slice_trials", config.bench_slice_trials, 0, limits::kMaxTrials));
  throughput.RejectUnknownKeys();

  if (root.Has("simulator")) {
    config.simulator =
        sim::SimulatorOptionsFromJson(root.Raw("simulator"), source + ": simulator");
  }

  root.RejectUnknownKeys();
  return config;
}

ReproduceConfig LoadReproduceConfig(const std::filesystem::path& path) {
  return ParseReproduceConfig(ReadInputFile(path, "a JSON config file"), path.string());
}

}  // namespace nicobench::pipeline
