// One unit of a study: the configuration's stages on one dataset (dataset seed) with one
// model seed (window stratification, SOM initialisation and order, ESN split and
// reservoirs), then every ablation on the same artifacts. Its result is a flat map of
// figure name -> value, fractions in [0, 1]:
//   table1/<arm|hand>/<active|phase_purity|action_purity|grasp_purity>
//   grid/<run>/<context>                           PRA of each grid run kept by the study
//   ablation/<name>/<ablation run>/<ctx-no|ctx-all> PRA of the ablation's ESN
//   ablation/online/table1/<arm|hand>/<metric>      Table 1 of the online maps
//   ablation/combined/table1/combined/<metric>      the combined map's own Table 1 figures
// and the seconds each step took (kept apart: timings are not part of study.json).
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/reproduce_config.h"
#include "bench/study/ablation.h"
#include "core/common/parallelism.h"
#include "datasets/dataset_io.h"

namespace nicobench::study {

struct UnitSeeds {
  std::uint64_t dataset = 0;
  std::uint64_t model = 0;
  friend bool operator==(const UnitSeeds&, const UnitSeeds&) = default;
};

struct UnitResult {
  UnitSeeds seeds;
  std::map<std::string, double> metrics;
  std::map<std::string, double> seconds;  // per step: "stages", "grid", "ablation/<name>"
};

// What the study keeps of the configuration's ESN grid: the runs the paper's Table 3 names
// (R1, R5, R8, R9; all runs if none of them is in the grid), each keeping its run index so
// its reservoir is the one `reproduce` draws.
pipeline::EsnGrid StudyGrid(const pipeline::EsnGrid& grid);
// The run the ablations use: the grid's single-trial run.
std::string AblationRun(const pipeline::EsnGrid& grid);
inline constexpr const char* kAblationContexts[] = {"ctx-no", "ctx-all"};

// Steps of one unit, for progress: stages, grid, one per ablation.
int UnitSteps(const std::vector<Ablation>& ablations);

// Runs one unit on `dataset` (made with seeds.dataset). `config` is the study's
// configuration; its seed is replaced by seeds.model. `step_done` is called after each
// step (may be empty).
// @throws InputError for bad configuration or data.
UnitResult RunStudyUnit(const Dataset& dataset, const pipeline::ReproduceConfig& config,
                        UnitSeeds seeds, const std::vector<Ablation>& ablations,
                        const Parallelism& parallelism, const std::function<void()>& step_done);

// The unit's file (seeds/<...>.json): {"key": key, "dataset_seed", "model_seed",
// "metrics": {...}, "seconds": {...}}; `key` identifies what produced it (configuration,
// ablations, commit), so that a file of another study is never reused.
nlohmann::json UnitResultToJson(const UnitResult& result, const nlohmann::json& key);
// The result in `document` when its key equals `key`, else nothing.
std::optional<UnitResult> UnitResultFromJson(const nlohmann::json& document,
                                             const nlohmann::json& key);

}  // namespace nicobench::study
