// The ESN grid config (bench/configs/esn_grid.json): shared settings and the list of
// reservoir runs, each evaluated with every listed context.
//
// Keys (all optional except "runs"; unknown keys are errors):
//   description (string), seed (uint, run seed: split and reservoir weights), stride (int,
//   frames per ESN step, 5), warmup_steps (int, 5), train_fraction (0..1, 0.8), batch_size
//   (trials in lockstep, 64), readout_bias (bool, true), input_scaling (> 0, 0.5),
//   connectivity ((0, 1], 0.1), contexts (list of ctx-no / ctx-act / ctx-dst / ctx-all,
//   all four), single_trial_run (name of the run used for the single-trial analysis;
//   default: the first run with 300 units, else the first run),
//   runs: list of {name, units, spectral_radius, leak, lambda [, input_scaling,
//   connectivity]} with unique names.
//   units_side_by_side (bool, true: in one process, the units run side by side, one per
//   thread; false: one after the other, each on every thread, as a benchmark of a unit's
//   latency wants; written back only when false).
//   Ablations (core/esn/esn_inputs.h): maps (both / arm / hand / combined, "both"),
//   som_input (bmu_weights / raw_features / bmu_one_hot, "bmu_weights"); written back
//   only when one differs from its default.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json_fwd.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "core/esn/esn_inputs.h"
#include "core/esn/reservoir.h"

namespace nicobench::pipeline {

struct EsnRunSpec {
  std::string name;
  esn::ReservoirConfig reservoir;  // seed and run_index filled from the grid
  double lambda = 1e-4;
};

struct EsnGrid {
  std::string description;
  std::uint64_t seed = 2026;
  int stride = esn::kDefaultStride;
  int warmup_steps = esn::kDefaultWarmupSteps;
  double train_fraction = 0.8;
  int batch_size = 64;
  bool readout_bias = true;
  bool units_side_by_side = true;
  std::vector<esn::Context> contexts;
  std::string single_trial_run;
  std::vector<EsnRunSpec> runs;
  // The SOM part of the ESN input (default: both maps' BMU weight vectors, the paper).
  esn::InputVariant input;
};

// @param file  named in error messages. @throws InputError naming the file and the key.
EsnGrid ParseEsnGrid(const nlohmann::json& json, std::string_view file);
// Reads and parses a grid file. @throws InputError if unreadable or invalid.
EsnGrid LoadEsnGrid(const std::filesystem::path& path);
// Keys the grid by `seed`: the split (grid.seed) and every run's reservoir weights
// (reservoir.seed), as `reproduce` and `study` key them by their run seed.
void ReseedEsnGrid(EsnGrid& grid, std::uint64_t seed);
// The grid as JSON (the same keys), for result files.
nlohmann::json EsnGridToJson(const EsnGrid& grid);

}  // namespace nicobench::pipeline
