#include "bench/study/study.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>

#include "bench/pipeline/reproduce.h"
#include "bench/pipeline/stage_configs.h"
#include "bench/pipeline/stopwatch.h"
#include "bench/report/results_document.h"
#include "bench/study/study_analysis.h"
#include "bench/study/study_report.h"
#include "bench/study/study_unit.h"
#include "core/common/build_info.h"
#include "core/common/check.h"
#include "core/common/output_file.h"
#include "core/common/progress.h"
#include "core/common/run_directory.h"
#include "core/distributed/communicator.h"
#include "datasets/dataset_io.h"
#include "sim/generator/generator.h"
#include "sim/model/robot_model.h"

namespace nicobench::study {

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

json AblationNames(const std::vector<Ablation>& ablations) {
  json out = json::array();
  for (Ablation a : ablations) out.push_back(std::string(AblationName(a)));
  return out;
}

std::string UnitFileName(UnitSeeds s) {
  char name[64];
  std::snprintf(name, sizeof name, "d%llu-m%llu.json", static_cast<unsigned long long>(s.dataset),
                static_cast<unsigned long long>(s.model));
  return name;
}

// The dataset of one dataset seed: cached (or generated into the cache) when the source
// tree is committed, else kept in the study directory for its other units.
struct ProducedDataset {
  fs::path path;
  bool reused = false;
  double seconds = 0.0;
};

ProducedDataset ProduceDataset(const pipeline::ReproduceConfig& base, std::uint64_t seed,
                               const fs::path& out, const Parallelism& parallelism,
                               bool progress) {
  pipeline::ReproduceConfig config = base;
  config.seed = seed;
  ProducedDataset d;
  d.path = pipeline::CachedDatasetPath(config, "datasets/generated");
  if (d.path.empty()) {
    d.path = out / "datasets" /
             ("dataset-" + std::to_string(config.trials) + "-s" + std::to_string(seed) + ".h5");
  }
  if (fs::exists(d.path)) {
    try {
      ReadDatasetHeader(d.path);
      d.reused = true;
      return d;
    } catch (const InputError& e) {
      std::cerr << "study: dataset " << d.path.string() << " cannot be read (" << e.what()
                << "); regenerating\n";
    }
  }
  fs::create_directories(d.path.parent_path());
  const auto start = pipeline::StageClock::now();
  const sim::RobotModel model = sim::RobotModel::Load(sim::DefaultUrdfPath());
  sim::GenerateOptions generate;
  generate.trials = config.trials;
  generate.seed = seed;
  generate.runner.simulator = config.simulator;
  generate.workers = parallelism.num_threads();
  generate.progress = progress;
  sim::GenerateDataset(model, generate, d.path);
  d.seconds = pipeline::SecondsSince(start);
  return d;
}

// The code a unit's figures depend on: the git trees of the stages and the unit runner
// (not of the statistics or the report, which are redone from the unit files anyway);
// with uncommitted changes there, the commit marked dirty.
std::string UnitCodeKey() {
  const std::string tree =
      SourceTreeHash({"core", "sim", "datasets", "bench/pipeline", "bench/configs",
                      "bench/study/study_unit.cc", "bench/study/ablation.cc", "cmake"});
  return tree.empty() ? "uncommitted " + GitCommit() : tree;
}

// The units in the order they run: the model axis first (one dataset for all), then the
// data axis' other datasets, so that each dataset is loaded once.
std::vector<UnitSeeds> Units(std::uint64_t base, int k) {
  std::vector<UnitSeeds> units;
  for (int i = 0; i < k; ++i) units.push_back({base, base + i});
  for (int i = 1; i < k; ++i) units.push_back({base + i, base});
  return units;
}

// A unit's earlier result in the study directory, if it is one of this configuration
// and code (`key`) for these seeds; damaged or foreign files are rerun.
std::optional<UnitResult> PreviousUnit(const fs::path& file, const json& key, UnitSeeds u) {
  if (!fs::exists(file)) return std::nullopt;
  try {
    std::optional<UnitResult> previous = UnitResultFromJson(report::ReadJsonFile(file), key);
    if (previous && previous->seeds == u) return previous;
  } catch (const InputError&) {
  }
  return std::nullopt;
}

// The units' results (run, or reused from the study directory) and their timings.
struct UnitRuns {
  std::map<std::pair<std::uint64_t, std::uint64_t>, UnitResult> results;  // (dataset, model)
  json timing_units = json::array(), timing_datasets = json::array();
  int units_run = 0;
  bool stopped = false;  // --stop-after-units reached
};

// Which units to run: those without a result of this key in the study directory (in unit
// order, at most options.stop_after_units of them); the others' results are read back.
struct UnitTodo {
  std::vector<int> run;  // indices into the units
  bool stopped = false;
};

UnitTodo FindUnitsToRun(const StudyOptions& options, const std::vector<UnitSeeds>& units,
                        const json& key, const fs::path& out, UnitRuns* runs) {
  UnitTodo todo;
  for (std::size_t i = 0; i < units.size(); ++i) {
    const UnitSeeds u = units[i];
    if (std::optional<UnitResult> previous = PreviousUnit(out / "seeds" / UnitFileName(u), key, u)) {
      runs->timing_units.push_back({{"unit", i},
                                    {"dataset_seed", u.dataset},
                                    {"model_seed", u.model},
                                    {"reused", true},
                                    {"seconds", previous->seconds}});
      runs->results[{u.dataset, u.model}] = std::move(*previous);
      continue;
    }
    if (options.stop_after_units > 0 &&
        static_cast<int>(todo.run.size()) >= options.stop_after_units) {
      todo.stopped = true;
      continue;
    }
    todo.run.push_back(static_cast<int>(i));
  }
  return todo;
}

// The units to run on `rank` of `ranks`. Every unit of a study has the same configuration,
// hence the same predicted cost, so the longest-first rule over ranks deals them out in
// unit order: unit k of the list to rank k mod ranks.
std::vector<int> UnitsOfRank(const std::vector<int>& todo, int rank, int ranks) {
  std::vector<int> mine;
  for (std::size_t k = 0; k < todo.size(); ++k) {
    if (static_cast<int>(k % static_cast<std::size_t>(ranks)) == rank) mine.push_back(todo[k]);
  }
  return mine;
}

// Runs `mine` (indices into `units`, in order) on this process, writing each unit's file as
// it finishes; one dataset in memory at a time.
void RunUnitList(const StudyOptions& options, const std::vector<UnitSeeds>& units,
                 const std::vector<int>& mine, const json& key, const fs::path& out,
                 const Parallelism& parallelism, bool show_progress, int rank, UnitRuns* runs) {
  const int steps = UnitSteps(options.ablations);
  Progress progress("study", static_cast<std::int64_t>(mine.size()) * steps, "steps",
                    show_progress && StderrIsTerminal());
  std::optional<std::uint64_t> loaded_seed;
  std::optional<Dataset> dataset;
  for (int i : mine) {
    const UnitSeeds u = units[static_cast<std::size_t>(i)];
    if (loaded_seed != u.dataset) {
      dataset.reset();
      const ProducedDataset d =
          ProduceDataset(options.config, u.dataset, out, parallelism, show_progress);
      runs->timing_datasets.push_back({{"dataset_seed", u.dataset},
                                       {"file", d.path.string()},
                                       {"reused", d.reused},
                                       {"generation_seconds", d.seconds},
                                       {"rank", rank}});
      const auto t0 = pipeline::StageClock::now();
      dataset = ReadDataset(d.path);
      runs->timing_datasets.back()["read_seconds"] = pipeline::SecondsSince(t0);
      loaded_seed = u.dataset;
    }
    UnitResult r = RunStudyUnit(*dataset, options.config, u, options.ablations, parallelism,
                                [&] { progress.Advance(); });
    WriteFileAtomically(out / "seeds" / UnitFileName(u), UnitResultToJson(r, key).dump(2) + "\n");
    runs->timing_units.push_back({{"unit", i},
                                  {"dataset_seed", u.dataset},
                                  {"model_seed", u.model},
                                  {"reused", false},
                                  {"seconds", r.seconds},
                                  {"rank", rank}});
    runs->results[{u.dataset, u.model}] = std::move(r);
    ++runs->units_run;
  }
  progress.Finish();
}

// Under mpirun: the datasets the units to run need, produced before any unit runs, dataset
// k of them (in order of first use) on rank k mod ranks, so that no two ranks write one
// file. Every rank then finds them present.
void ProduceDatasetsOverRanks(const StudyOptions& options, const std::vector<UnitSeeds>& units,
                              const std::vector<int>& todo, const fs::path& out,
                              const Parallelism& parallelism, const Communicator& world,
                              UnitRuns* runs) {
  std::vector<std::uint64_t> seeds;
  for (int i : todo) {
    const std::uint64_t seed = units[static_cast<std::size_t>(i)].dataset;
    if (std::find(seeds.begin(), seeds.end(), seed) == seeds.end()) seeds.push_back(seed);
  }
  for (std::size_t k = 0; k < seeds.size(); ++k) {
    if (static_cast<int>(k % static_cast<std::size_t>(world.size())) != world.rank()) continue;
    const ProducedDataset d =
        ProduceDataset(options.config, seeds[k], out, parallelism, /*progress=*/false);
    if (!d.reused) {
      runs->timing_datasets.push_back({{"dataset_seed", seeds[k]},
                                       {"file", d.path.string()},
                                       {"reused", false},
                                       {"generation_seconds", d.seconds},
                                       {"rank", world.rank()}});
    }
  }
  world.Barrier();
}

// Rank 0's UnitRuns gains every other rank's results and timings (a collective).
void GatherUnitRuns(const json& key, const Communicator& world, UnitRuns* runs) {
  json local = {{"units", json::array()},
                {"timing_units", runs->timing_units},
                {"timing_datasets", runs->timing_datasets}};
  if (!world.is_root()) {
    for (const auto& [seeds, result] : runs->results) {
      local["units"].push_back(UnitResultToJson(result, key));
    }
  }
  const std::vector<std::string> parts = world.GatherToRoot(world.is_root() ? "" : local.dump());
  if (!world.is_root()) return;
  for (std::size_t r = 1; r < parts.size(); ++r) {
    const json part = json::parse(parts[r]);
    for (const json& unit : part["units"]) {
      // Doubles round-trip through nlohmann's shortest exact text: the same bits.
      std::optional<UnitResult> result = UnitResultFromJson(unit, key);
      NB_DEMAND(result.has_value());
      runs->results[{result->seeds.dataset, result->seeds.model}] = std::move(*result);
      ++runs->units_run;
    }
    for (const json& t : part["timing_units"]) runs->timing_units.push_back(t);
    for (const json& t : part["timing_datasets"]) runs->timing_datasets.push_back(t);
  }
  std::stable_sort(runs->timing_units.begin(), runs->timing_units.end(),
                   [](const json& a, const json& b) { return a["unit"] < b["unit"]; });
}

// Every unit's result on rank 0 (other ranks: theirs only): read back, or run here or, under
// mpirun, on the rank the plan gives it.
UnitRuns RunUnits(const StudyOptions& options, const std::vector<UnitSeeds>& units, const json& key,
                  const fs::path& out, const Parallelism& parallelism, const Communicator& world) {
  UnitRuns runs;
  // Rank 0 reads the study directory and tells the others what is left to run.
  UnitTodo todo;
  if (world.is_root()) todo = FindUnitsToRun(options, units, key, out, &runs);
  if (world.distributed()) {
    std::string bytes;
    if (world.is_root()) bytes = json{{"run", todo.run}, {"stopped", todo.stopped}}.dump();
    world.Broadcast(&bytes);
    const json decided = json::parse(bytes);
    todo.run = decided["run"].get<std::vector<int>>();
    todo.stopped = decided["stopped"].get<bool>();
    fs::create_directories(out / "seeds");
    ProduceDatasetsOverRanks(options, units, todo.run, out, parallelism, world, &runs);
  }
  const std::vector<int> mine = UnitsOfRank(todo.run, world.rank(), world.size());
  RunUnitList(options, units, mine, key, out, parallelism, options.progress && world.is_root(),
              world.rank(), &runs);
  if (world.distributed()) GatherUnitRuns(key, world, &runs);
  runs.stopped = todo.stopped;
  return runs;
}

// study.json's content: the statistics over both seed axes.
json AnalyseUnits(const StudyOptions& options, const pipeline::EsnGrid& grid,
                  const UnitRuns& runs) {
  const std::uint64_t base = options.config.seed;
  StudyAxes axes;
  for (int i = 0; i < options.seeds; ++i) {
    axes.data.push_back(runs.results.at({base + i, base}));
    axes.model.push_back(runs.results.at({base, base + i}));
  }
  StudyDescription description;
  description.config = options.config.ToJson();
  description.git_commit = GitCommit();
  description.base_seed = base;
  description.seeds = options.seeds;
  description.ablations = options.ablations;
  description.ablation_run = AblationRun(grid);
  for (const pipeline::EsnRunSpec& r : grid.runs) description.grid_runs.push_back(r.name);
  return AnalyseStudy(description, axes);
}

// The figures, the timings, study.md and, last, study.json: a study.json always describes
// the files beside it.
void WriteStudyFiles(const json& study, const UnitRuns& runs, const fs::path& out,
                     const Parallelism& parallelism, int ranks,
                     pipeline::StageClock::time_point start) {
  fs::create_directories(out / "figures");
  DrawForestPlot(study, out / "figures" / "forest.png");
  WriteFileAtomically(out / "study_timings.json",
                      json{{"units", runs.timing_units},
                           {"datasets", runs.timing_datasets},
                           {"units_run", runs.units_run},
                           {"threads", parallelism.num_threads()},
                           {"ranks", ranks},
                           {"wall_seconds", pipeline::SecondsSince(start)}}
                              .dump(2) +
                          "\n");
  WriteFileAtomically(out / "study.md", StudyMarkdown(study));
  WriteFileAtomically(out / "study.json", study.dump(2) + "\n");
}

}  // namespace

fs::path DefaultStudyDir(const StudyOptions& o) {
  // Units of another configuration in it are not reused (their key differs): rerun.
  return fs::path("results/studies") /
         (o.config.preset + "-s" + std::to_string(o.config.seed) + "-k" + std::to_string(o.seeds));
}

json RunStudy(const StudyOptions& options, const Communicator* ranks) {
  const Communicator& world = ranks != nullptr ? *ranks : Communicator::World();
  const auto study_start = pipeline::StageClock::now();
  NB_THROW_UNLESS(options.seeds >= 1 && options.seeds <= kMaxSeeds,
                  "--seeds: expected 1.." << kMaxSeeds << ", got " << options.seeds);
  const pipeline::ReproduceConfig& config = options.config;
  NB_THROW_UNLESS(
      config.seed + options.seeds <= static_cast<std::uint64_t>(pipeline::limits::kMaxSeed),
      "seed: expected seed + seeds <= " << pipeline::limits::kMaxSeed);
  const Parallelism parallelism(options.threads);
  const fs::path out = options.out_dir.empty() ? DefaultStudyDir(options) : options.out_dir;
  // Checked before any work: the grid file, the output directory and its lock.
  const pipeline::EsnGrid grid = StudyGrid(pipeline::EsnGridOf(config));
  // Rank 0 holds the directory; under mpirun the others write their units' files into it.
  std::optional<RunDirectory> run_directory;
  if (world.is_root()) {
    run_directory.emplace(out);
    std::error_code ignored;
    for (const char* stale : {"study.json", "study.md"}) fs::remove(out / stale, ignored);
    fs::create_directories(out / "seeds");
  }

  const json key = {{"config", config.ToJson()},
                    {"ablations", AblationNames(options.ablations)},
                    {"code", UnitCodeKey()}};
  const std::vector<UnitSeeds> units = Units(config.seed, options.seeds);
  if (world.is_root()) {
    std::cerr << "study: preset " << config.preset << ", " << options.seeds << " seeds from "
              << config.seed << " (" << units.size() << " units), ablations "
              << AblationNames(options.ablations).dump() << ", " << parallelism.num_threads()
              << " threads";
    if (world.distributed()) std::cerr << " x " << world.size() << " ranks";
    std::cerr << " -> " << out.string() << "\n";
  }
  const UnitRuns runs = RunUnits(options, units, key, out, parallelism, world);
  if (!world.is_root()) return nullptr;  // rank 0 writes
  if (runs.stopped) {
    std::cerr << "study: stopped after " << runs.units_run << " units, as asked\n";
    return nullptr;
  }
  const json study = AnalyseUnits(options, grid, runs);
  WriteStudyFiles(study, runs, out, parallelism, world.size(), study_start);
  std::cerr << "study: wrote " << (out / "study.json").string()
            << ", study.md, figures/forest.png (" << runs.units_run << " units run, "
            << units.size() - runs.units_run << " reused)\n";
  return study;
}

}  // namespace nicobench::study
