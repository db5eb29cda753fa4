// The configuration of one `nicobench reproduce` run: two presets (`paper`, the default
// reproduction; `small`, a few hundred trials for CI) and JSON files that override them.
//
// A config file is an object whose keys are those of ToJson(); "preset" selects the base:
//   {"preset": "small", "trials": 300, "som": {"arm": {"rows": 20, "cols": 20}}}
// Unknown keys and out-of-range values are errors naming the file and key.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <vector>

#include "sim/generator/simulator_options.h"

namespace nicobench::pipeline {

// The accepted range of every value a user gives, shared by the config reader and the
// command line so that both accept and refuse the same values.
namespace limits {
inline constexpr long long kMaxTrials = 1000000;
inline constexpr long long kMinReproduceTrials = 7;  // one per action
inline constexpr long long kMaxSeed = 1ll << 62;
inline constexpr long long kMaxWindow = 600;  // frames: 10 s at 60 Hz, longer than any phase
inline constexpr double kMaxTau = 2.0;        // Ward heights of |r| distances stay below 2
inline constexpr long long kMaxGridSide = 200;
inline constexpr long long kMaxEpochs = 10000;
inline constexpr long long kMinImageSide = 16;
inline constexpr long long kMaxImageSide = 8192;
inline constexpr long long kMaxRepetitions = 1000;
inline constexpr long long kMaxThreads = 1024;
inline constexpr long long kMaxHorizon = 50;         // prediction steps ahead
inline constexpr long long kMaxImaginePrefix = 10000;  // observed steps before imagining
}  // namespace limits

struct SomGridSpec {
  int rows = 0;
  int cols = 0;
};

struct ReproduceConfig {
  std::string preset = "paper";
  int trials = 4200;
  std::uint64_t seed = 0;

  // Feature analysis and windowing (paper sections 2.2-2.3).
  double tau = 0.7;
  // SOM and ESN inputs: "paper" (the paper's 22 features) or "cut" (our cut at tau).
  std::string feature_selection = "paper";
  int window_length = 30;
  int window_stride = 15;

  // Self-Organising Maps (section 3).
  SomGridSpec arm_grid{35, 35};
  SomGridSpec hand_grid{18, 18};
  int som_epochs = 10;
  std::vector<SomGridSpec> arm_grid_search{{25, 25}, {30, 30}, {35, 35}};

  // Echo State Networks (section 4): the grid file holds runs, contexts, stride, warm-up
  // and split; its seed is replaced by the run seed.
  std::filesystem::path esn_grid = "bench/configs/esn_grid.json";

  // Next-primitive prediction (bench/pipeline/prediction_stage.h) on the ESN stage's inputs:
  // these runs of the grid (each must be in it) and contexts, H steps ahead, and the
  // closed-loop imagination after warm-up + `imagine_prefix` observed steps (0: off).
  bool prediction = true;
  std::vector<std::string> prediction_runs = {"R1", "R5", "R8", "R9"};
  std::vector<std::string> prediction_contexts = {"ctx-no", "ctx-all"};
  int prediction_horizon = 5;
  int imagine_prefix = 10;

  // Offscreen snapshots: one contact sheet per action.
  bool snapshots = true;
  std::string snapshot_camera = "front";
  int snapshot_width = 320;
  int snapshot_height = 240;

  // Throughput and scaling: `nicobench bench`'s stages at 1 and 2 threads on the run's
  // first `bench_slice_trials` trials (bench_slice.h), the median of `bench_repetitions`
  // timed runs each. Lighter than `bench`'s defaults (3 repetitions after a warm-up call, 56
  // generate trials): the run's artifacts are warm already (every stage just ran), and
  // generation, the longest measurement, is timed once on 28 trials.
  bool bench = true;
  int bench_repetitions = 2;
  bool bench_warmup = false;       // an untimed call before each stage's repetitions
  int bench_generate_trials = 28;  // trials simulated per generate repetition
  // Timed repetitions of generate (0: bench_repetitions): one, as generate takes about half
  // the stage's time at two.
  int bench_generate_repetitions = 1;
  bool bench_peaks = true;         // machine peaks and each stage's share of its peak
  // 3 x 196 trials: every action, object and grasp equally often (bench_slice.h), about
  // 14 % of the paper's run; 0: every trial of the run.
  int bench_slice_trials = 588;

  // The simulator's mechanisms (key `simulator`, the format of `generate --simulator`).
  sim::SimulatorOptions simulator;

  nlohmann::json ToJson() const;
};

// @throws InputError for an unknown preset name.
ReproduceConfig PresetConfig(const std::string& name);

// Reads a config file: the preset it names (default "paper"), overridden by its keys.
// @throws InputError naming the file and key on any unknown key or bad value.
ReproduceConfig LoadReproduceConfig(const std::filesystem::path& path);
ReproduceConfig ParseReproduceConfig(const std::string& text, const std::string& source);

}  // namespace nicobench::pipeline
