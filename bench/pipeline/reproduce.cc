#include "bench/pipeline/reproduce.h"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <vector>

#include "bench/pipeline/bench_slice.h"
#include "bench/pipeline/distributed_esn.h"
#include "bench/pipeline/distributed_features.h"
#include "bench/pipeline/distributed_som.h"
#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/memory_high_water.h"
#include "bench/pipeline/prediction_stage.h"
#include "bench/pipeline/run_report.h"
#include "bench/pipeline/stage_configs.h"
#include "bench/pipeline/stopwatch.h"
#include "bench/report/results_document.h"
#include "bench/report/results_schema.h"
#include "core/common/build_info.h"
#include "core/common/check.h"
#include "core/common/run_directory.h"
#include "core/distributed/communicator.h"
#include "datasets/dataset_io.h"
#include "datasets/labels.h"
#include "datasets/schema.h"
#include "sim/generator/generator.h"
#include "sim/model/robot_model.h"
#include "sim/render/camera.h"
#include "sim/render/egl_context.h"
#include "sim/render/trial_snapshots.h"

namespace nicobench::pipeline {

namespace fs = std::filesystem;

namespace {

// FNV-1a, 64 bits: a stable, dependency-free name for a configuration.
std::string HashHex(const std::string& text) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ull;
  }
  char buffer[17];
  std::snprintf(buffer, sizeof buffer, "%016llx", static_cast<unsigned long long>(h));
  return buffer;
}

std::string DefaultRunName() {
  std::string stamp = report::UtcTimestamp();  // YYYY-MM-DDTHH:MM:SSZ
  for (char& c : stamp) {
    if (c == ':') c = '-';
  }
  const std::string& commit = GitCommit();
  return stamp + "-" + (commit == "unknown" ? commit : commit.substr(0, 8));
}

// Prints "[k/8] stage ... done in s" lines: one line per stage, whatever the terminal.
// Also records each stage's peak resident memory (the mark reset at its start where the
// kernel allows).
// Every rank calls Begin and End for every stage, in the same order: End gathers each
// rank's peak RSS of the stage (a collective), and only rank 0 prints.
class StageLog {
 public:
  static constexpr int kStages = 8;
  StageLog(std::map<std::string, double>* seconds, std::map<std::string, double>* cpu_seconds,
           report::MemorySection* memory, const Communicator& world)
      : seconds_(seconds), cpu_seconds_(cpu_seconds), memory_(memory), world_(world) {
    memory_->stage_reset = true;
    memory_->stage_peak_rss_bytes.emplace();
    if (world_.distributed()) {
      memory_->ranks = world_.size();
      memory_->rank_peak_rss_bytes.emplace(world_.size(), 0);
      memory_->rank_stage_peak_rss_bytes.emplace();
    }
  }
  void Begin(const std::string& stage, const std::string& what) {
    ++index_;
    stage_ = stage;
    // The hand-over since the last stage (one stage's outputs made into the next one's
    // inputs) counts toward the run's peak and the rank's, though toward no stage's.
    handover_peak_ = ReadMemoryUsage().peak_bytes;
    if (!ResetPeakMemory()) memory_->stage_reset = false;
    start_ = StageClock::now();
    cpu_start_ = ProcessCpuSeconds();
    if (world_.is_root()) {
      std::cerr << "[" << index_ << "/" << kStages << "] " << stage << ": " << what << "\n";
    }
  }
  double End(const std::string& summary) {
    const double s = SecondsSince(start_);
    (*seconds_)[stage_] = s;
    (*cpu_seconds_)[stage_] = ProcessCpuSeconds() - cpu_start_;
    const std::int64_t peak = ReadMemoryUsage().peak_bytes;
    std::int64_t largest = peak;
    std::int64_t run_peak = std::max(peak, handover_peak_);
    if (world_.distributed()) {
      // Each rank's stage peak in its slot, its hand-over peak in slot size + rank; the sum
      // fills every slot on every rank.
      const int n = world_.size();
      std::vector<std::int64_t> peaks(2 * n, 0);
      peaks[world_.rank()] = peak;
      peaks[n + world_.rank()] = handover_peak_;
      world_.OrderedSum(std::span<std::int64_t>(peaks));
      largest = *std::max_element(peaks.begin(), peaks.begin() + n);
      run_peak = *std::max_element(peaks.begin(), peaks.end());
      for (int r = 0; r < n; ++r) {
        (*memory_->rank_peak_rss_bytes)[r] =
            std::max({(*memory_->rank_peak_rss_bytes)[r], peaks[r], peaks[n + r]});
      }
      peaks.resize(n);
      (*memory_->rank_stage_peak_rss_bytes)[stage_] = std::move(peaks);
    }
    (*memory_->stage_peak_rss_bytes)[stage_] = largest;
    memory_->peak_rss_bytes = std::max(memory_->peak_rss_bytes.value_or(0), run_peak);
    if (world_.is_root()) {
      char line[64];
      std::snprintf(line, sizeof line, "%.1f s", s);
      std::cerr << "[" << index_ << "/" << kStages << "] " << stage_ << ": " << summary << " ("
                << line << ")\n";
    }
    return s;
  }

 private:
  std::map<std::string, double>* seconds_;
  std::map<std::string, double>* cpu_seconds_;
  report::MemorySection* memory_;
  const Communicator& world_;
  int index_ = 0;
  std::string stage_;
  StageClock::time_point start_;
  double cpu_start_ = 0.0;
  std::int64_t handover_peak_ = 0;  // the peak between the last stage and this one
};

report::DatasetSection DatasetSectionOf(const DatasetHeader& h, const fs::path& path,
                                        bool reused) {
  const std::int64_t frames = h.frame_count;
  const std::int64_t trials = h.trial_count();
  nlohmann::json stats = nlohmann::json::object();
  if (!h.generation_stats.empty()) stats = nlohmann::json::parse(h.generation_stats);
  const double seconds = stats.value("wall_seconds", 0.0);
  report::DatasetSection section;
  section.trials = trials;
  section.frames = frames;
  section.variables = kColumnCount;
  section.actions = static_cast<int>(h.action_names.size());
  section.phases = static_cast<int>(h.phase_names.size());
  section.mean_frames_per_trial = trials > 0 ? static_cast<double>(frames) / trials : 0.0;
  section.generation_seconds = seconds;
  section.frames_per_second = seconds > 0 ? frames / seconds : 0.0;
  section.retries_by_cause =
      stats.value("retries", nlohmann::json::object()).get<std::map<std::string, std::int64_t>>();
  section.file = path.string();
  section.reused = reused;
  return section;
}

std::vector<std::string> Names(const FeatureAnalysis& a, const std::vector<int>& indices) {
  std::vector<std::string> names;
  for (int i : indices) names.push_back(a.candidate_names[i]);
  return names;
}

report::FeaturesSection FeaturesSectionOf(const FeatureArtifacts& f) {
  const FeatureAnalysis& analysis = f.analysis;
  const features::FeatureSelection& selection = analysis.selection;
  report::FeaturesSection section;
  section.candidates = static_cast<int>(analysis.candidate_columns.size());
  section.selected = static_cast<int>(selection.arm.size() + selection.hand.size());
  section.arm = static_cast<int>(selection.arm.size());
  section.hand = static_cast<int>(selection.hand.size());
  section.context = static_cast<int>(selection.context.size());
  section.clusters = static_cast<int>(selection.clusters.size());
  section.tau = selection.tau;
  section.candidate_names = analysis.candidate_names;
  section.selected_names = Names(analysis, selection.selected);
  section.arm_names = Names(analysis, selection.arm);
  section.hand_names = Names(analysis, selection.hand);
  section.selection = FeatureSelectionModeName(f.config.selection);
  section.som_arm_names = f.sets.arm_names;
  section.som_hand_names = f.sets.hand_names;
  return section;
}

report::WindowsSection WindowsSectionOf(const FeatureArtifacts& f) {
  const std::vector<std::int64_t>& stratified = f.som_inputs.stratified_per_action;
  const std::int64_t actions_present = std::max<std::int64_t>(
      1, std::count_if(stratified.begin(), stratified.end(), [](std::int64_t n) { return n > 0; }));
  report::WindowsSection section;
  section.per_action = f.som_inputs.total_windows() / actions_present;
  section.total = f.som_inputs.total_windows();
  section.before_stratification = f.som_inputs.windows_before_stratification;
  section.length = f.config.windows.width;
  section.stride = f.config.windows.stride;
  return section;
}

report::SomMapSection GridSearchSectionOf(const som::GridSearchRow& row) {
  report::SomMapSection section;
  section.rows = row.rows;
  section.cols = row.cols;
  section.active = row.active;
  section.phase_purity = row.phase_purity;
  section.action_purity = row.action_purity;
  section.grasp_purity = row.grasp_purity;
  section.quantization_error = row.quantization_error;
  section.topographic_error = row.topographic_error;
  return section;
}

// results.json's map: som.json's map without its configuration and history.
report::SomMapSection SomMapSectionOf(const TrainedMap& m) {
  const metrics::SomReport& r = m.report;
  report::SomMapSection section = GridSearchSectionOf(
      {m.config.rows, m.config.cols, r.active, r.phase_purity, r.action_purity, r.grasp_purity,
       r.quantization_error, r.topographic_error});
  section.train_seconds = m.train_seconds;
  return section;
}

report::SomSection SomSectionOf(const SomArtifacts& som) {
  report::SomSection section;
  section.arm = SomMapSectionOf(som.maps.arm);
  section.hand = SomMapSectionOf(som.maps.hand);
  section.grid_search.emplace();
  for (const som::GridSearchRow& row : som.maps.grid_search) {
    section.grid_search->push_back(GridSearchSectionOf(row));
    section.grid_search->back().map = "arm";
  }
  return section;
}

report::EsnSection EsnSectionOf(const EsnStageResult& esn) {
  report::EsnSection section;
  section.train_trials = static_cast<int>(esn.split.train.size());
  section.test_trials = static_cast<int>(esn.split.test.size());
  section.runs.emplace();
  for (const EsnRunResult& r : esn.runs) {
    report::EsnRunEntry& run = section.runs->emplace_back();
    run.run = r.run;
    run.N = r.reservoir.units;
    run.rho = r.reservoir.spectral_radius;
    run.alpha = r.reservoir.leak;
    run.lambda = r.lambda;
    run.context = std::string(esn::ContextName(r.context));
    run.dims = r.dims;
    run.train_steps = r.train_steps;
    run.test_steps = r.test_steps;
    run.pra = r.evaluation.pra;
    run.seconds = r.seconds;
  }
  return section;
}

report::PredictionHorizonEntry HorizonEntryOf(const esn::HorizonMetrics& m, const char* method) {
  report::PredictionHorizonEntry e;
  e.h = m.horizon;
  e.method = method;
  e.samples = m.samples;
  e.arm_top1 = m.arm_top1;
  e.hand_top1 = m.hand_top1;
  e.both_top1 = m.both_top1;
  e.arm_grid_distance = m.arm_grid_distance;
  e.hand_grid_distance = m.hand_grid_distance;
  e.rmse = m.rmse;
  e.phase_accuracy = m.phase_accuracy;
  return e;
}

report::PredictionSection PredictionSectionOf(const PredictionArtifacts& p) {
  report::PredictionSection section;
  section.horizon = p.result.horizon;
  section.imagine_prefix = p.options.imagine_prefix;
  section.runs.emplace();
  for (const PredictionRunResult& r : p.result.runs) {
    report::PredictionRunEntry& run = section.runs->emplace_back();
    run.run = r.run;
    run.context = std::string(esn::ContextName(r.context));
    run.N = r.units;
    run.lambda = r.lambda;
    run.train_samples = r.train_samples;
    run.pra = r.pra;
    run.horizons.emplace();
    for (int h = 0; h < p.result.horizon; ++h) {
      run.horizons->push_back(HorizonEntryOf(r.evaluation.model[h], "model"));
      run.horizons->push_back(HorizonEntryOf(r.evaluation.persistence[h], "persistence"));
      run.horizons->push_back(HorizonEntryOf(r.evaluation.markov[h], "markov"));
      if (!r.evaluation.support.empty()) {
        run.horizons->push_back(HorizonEntryOf(r.evaluation.support[h], "model_support"));
      }
    }
    if (p.options.imagine_prefix > 0) {
      const ImaginationSummary& im = r.imagination;
      run.imagination = report::ImaginationEntry{im.trials,
                                                 im.mean_imagined_steps,
                                                 im.esn_steps_until_wrong,
                                                 im.markov_steps_until_wrong,
                                                 im.esn_in_order_fraction,
                                                 im.markov_in_order_fraction,
                                                 im.esn_support_steps_until_wrong,
                                                 im.esn_support_in_order_fraction};
    }
    run.seconds = r.seconds;
  }
  return section;
}

PredictionOptions PredictionOptionsOf(const ReproduceConfig& config) {
  PredictionOptions options;
  options.runs = config.prediction_runs;
  options.contexts.clear();
  for (const std::string& name : config.prediction_contexts) {
    options.contexts.push_back(esn::ParseContext(name, "prediction.contexts"));
  }
  options.horizon = config.prediction_horizon;
  options.imagine_prefix = config.imagine_prefix;
  return options;
}

double BestPra(const EsnStageResult& esn) {
  double best = 0.0;
  for (const EsnRunResult& r : esn.runs) best = std::max(best, r.evaluation.pra);
  return best;
}

report::SingleTrialSection SingleTrialSectionOf(const SingleTrialAnalysis& single) {
  auto correct = [&](const std::vector<int>& predicted) {
    int n = 0;
    for (std::size_t i = 0; i < predicted.size() && i < single.truth.size(); ++i) {
      n += predicted[i] == single.truth[i];
    }
    return n;
  };
  report::SingleTrialSection section;
  section.trial = single.trial_id;
  section.action = std::string(ActionNames()[single.action]);
  section.run = single.run;
  section.steps = single.steps;
  section.evaluated_steps = static_cast<int>(single.truth.size());
  section.ctx_no_correct = correct(single.ctx_no);
  section.ctx_all_correct = correct(single.ctx_all);
  section.ctx_no_accuracy = std::max(0.0, single.ctx_no_accuracy);
  section.ctx_all_accuracy = std::max(0.0, single.ctx_all_accuracy);
  section.unique_neurons = single.unique_arm_neurons;
  return section;
}

// The dataset of the configuration: the cached one when the same configuration and code
// made it before, else generated (into the cache, or into the run directory).
fs::path ProduceDataset(const ReproduceOptions& options, const fs::path& out,
                        const Parallelism& parallelism, bool* reused) {
  const ReproduceConfig& config = options.config;
  fs::path path =
      options.reuse_dataset ? CachedDatasetPath(config, "datasets/generated") : fs::path();
  *reused = !path.empty() && fs::exists(path);
  if (*reused) {
    // An unreadable cache file (truncated, not HDF5, an older format) is set aside and
    // regenerated, not left to fail every later run.
    try {
      ReadDatasetHeader(path);
      return path;
    } catch (const InputError& e) {
      const fs::path aside = path.string() + ".broken";
      std::cerr << "reproduce: cached dataset cannot be read (" << e.what() << "); moved to "
                << aside.string() << ", regenerating\n";
      std::error_code ignored;
      fs::rename(path, aside, ignored);
      *reused = false;
    }
  }
  if (path.empty()) path = out / "dataset.h5";
  const sim::RobotModel model = sim::RobotModel::Load(sim::DefaultUrdfPath());
  sim::GenerateOptions generate;
  generate.trials = config.trials;
  generate.seed = config.seed;
  generate.runner.simulator = config.simulator;
  generate.workers = parallelism.num_threads();
  generate.progress = options.progress;
  sim::GenerateDataset(model, generate, path);
  return path;
}

// One contact sheet per action, from `dataset`: the run's dataset or any subset holding the
// first trial of each action (SnapshotTrials); without EGL the run goes on without them.
std::string WriteSnapshots(const ReproduceConfig& config, const Dataset& dataset,
                           const fs::path& out) {
  if (!config.snapshots) return "disabled by the configuration";
  try {
    const auto sheets = render::WriteActionContactSheets(
        dataset, out / "snapshots", config.snapshot_camera,
        {.width = config.snapshot_width, .height = config.snapshot_height});
    return std::to_string(sheets.size()) + " contact sheets";
  } catch (const render::EglUnavailableError& e) {
    std::cerr << "reproduce: snapshots skipped: " << e.what() << "\n";
    return "skipped (no EGL)";
  }
}

// `throughput`, `scaling` and `throughput_config` of the run: the stages timed on the run's
// own artifacts, at 1 and 2 threads.
std::string MeasureThroughput(const ReproduceConfig& config, const StageBenchInputs& inputs,
                              bool progress, report::Results* results) {
  if (!config.bench) return "disabled by the configuration";
  StageBenchOptions bench;
  bench.threads_list = {1, 2};
  bench.repetitions = config.bench_repetitions;
  bench.warmup = config.bench_warmup;
  bench.generate_trials = config.bench_generate_trials;
  bench.generate_repetitions = config.bench_generate_repetitions;
  bench.machine_peaks = config.bench_peaks;
  // n = 1,024 products (2.1 GFLOP each) instead of bench's 1,536: the same SGEMM and DGEMM
  // peaks within the noise (medians of 3 side by side, 1 and 2 threads) in half the time.
  bench.peak_options.gemm_size = 1024;
  bench.show_progress = progress;
  const StageBenchResult measured = RunStageBench(inputs, bench);
  PutMeasurements(measured, results);
  std::cerr << StageBenchTable(measured, bench.threads_list);
  std::cerr << "throughput: setup " << measured.setup_seconds << " s, machine peaks "
            << measured.peaks_seconds << " s\n";
  return std::to_string(measured.throughput.size()) + " measurements";
}

// results.json (atomically), then every figure and report.md drawn from the run's files;
// returns results.json as written.
nlohmann::json WriteReport(const report::RunMeta& meta, const fs::path& out,
                           const Parallelism& parallelism, const report::Results& results) {
  report::WriteResultsJson(out / "results.json", report::ToJson(results), meta);
  RedrawRun(out, parallelism);
  return report::ReadJsonFile(out / "results.json");
}

// Everything the stages will need that can be checked before the first one runs: the ESN
// grid, the prediction runs, the snapshot camera.
void CheckBeforeStages(const ReproduceConfig& config) {
  const EsnGrid grid = LoadEsnGrid(config.esn_grid);
  if (config.prediction) {
    for (const std::string& name : config.prediction_runs) FindEsnRun(grid, name);
  }
  if (config.snapshots) {
    const auto& names = render::CameraNames();
    std::string list;
    for (const std::string& name : names) list += (list.empty() ? "" : ", ") + name;
    NB_THROW_UNLESS(
        std::find(names.begin(), names.end(), config.snapshot_camera) != names.end(),
        "snapshots.camera: expected one of " << list << ", got '" << config.snapshot_camera << "'");
  }
}

// The run directory's name; it holds the time, so rank 0's is everyone's.
fs::path RunDirectoryName(const ReproduceOptions& options, const Communicator& world) {
  std::string name = options.out_dir.empty()
                         ? (fs::path("results/runs") / DefaultRunName()).string()
                         : options.out_dir.string();
  world.Broadcast(&name);
  return name;
}

// The run's dataset (HeldDataset), rank 0 having generated or reused the file.
struct RunDataset {
  fs::path path;
  bool reused = false;
  HeldDataset held;
};

RunDataset LoadRunDataset(const ReproduceOptions& options, const fs::path& out,
                          const Parallelism& parallelism, const Communicator& world) {
  RunDataset d;
  std::string name;
  if (world.is_root()) name = ProduceDataset(options, out, parallelism, &d.reused).string();
  world.Broadcast(&name);
  d.path = name;
  d.held = HoldDataset(d.path, world);
  return d;
}

// The ESN stage's inputs: under mpirun every rank gathers all trials' steps without their
// features (small) from the rows it holds, which are not read again (a second copy beside
// them doubled a rank's peak); the features stay with the rows' rank (distributed_esn.h).
EsnInputs EsnInputsOfRun(const RunDataset& dataset, const FeatureArtifacts& features,
                         const SomArtifacts& som, const EsnGrid& grid, const Communicator& world,
                         CommunicationVolume* volume) {
  if (!world.distributed())
    return MakeEsnInputs(*dataset.held.whole, features.sets, som, grid.stride);
  EsnInputs inputs;
  inputs.layout = LayoutOfFeatureSets(features.sets);
  inputs.trials = GatherTrialSteps(dataset.held.part, dataset.held.plan, inputs.layout, grid.stride,
                                   world, volume);
  inputs.arm = som.arm_codebook;
  inputs.hand = som.hand_codebook;
  inputs.combined = som.combined_codebook;
  return inputs;
}

// Under mpirun, the stage's collectives as rank 0 saw them (CommunicationVolume): recorded in
// results.json's `communication` and returned for the stage's log line; nothing in one process.
std::string CollectivesOfStage(const std::string& stage, const CommunicationVolume& volume,
                               const Communicator& world, report::Results* results) {
  if (!world.distributed()) return "";
  report::CommunicationSection& section =
      results->communication ? *results->communication : results->communication.emplace();
  section.ranks = world.size();
  if (!section.stage_bytes) section.stage_bytes.emplace();
  if (!section.stage_seconds) section.stage_seconds.emplace();
  (*section.stage_bytes)[stage] = volume.bytes;
  (*section.stage_seconds)[stage] = volume.seconds;
  char text[96];
  std::snprintf(text, sizeof text, "; collectives %.1f MB, %.1f s on rank 0",
                static_cast<double>(volume.bytes) / 1e6, volume.seconds);
  return text;
}

// Where a run's stages write, and who writes: rank 0 alone under mpirun.
struct RunPlace {
  fs::path out;
  nlohmann::json provenance;  // the dataset and the commit, in every artifact
  bool writes = true;
};

std::string PredictionStageDescription(const ReproduceConfig& config) {
  if (!config.prediction) return "disabled by the configuration";
  return std::to_string(config.prediction_runs.size() * config.prediction_contexts.size()) +
         " runs, H = " + std::to_string(config.prediction_horizon);
}

// The prediction stage on the ESN stage's inputs, which every rank holds: under mpirun rank 0
// scores and writes, the imagination is divided over the ranks; returns the stage's log line.
// The grid widths of the two maps, for the prediction's grid distances.
esn::MapWidths MapWidthsOf(const SomArtifacts& som) {
  return {som.maps.arm.config.cols, som.maps.hand.config.cols};
}

std::string RunPredictionStageOfRun(const ReproduceConfig& config, const EsnInputs& inputs,
                                    const EsnGrid& grid, const SomArtifacts& som,
                                    const EsnArtifacts& esn, const RunPlace& place,
                                    const Parallelism& parallelism, const Communicator& world,
                                    report::Results* results) {
  if (!config.prediction) return "skipped";
  const PredictionArtifacts prediction =
      PredictionStage().Run(inputs, grid, PredictionOptionsOf(config), MapWidthsOf(som),
                            parallelism, &esn.result, &world);
  if (!world.is_root()) return "on rank 0";
  prediction.Write(place.out / "esn", place.provenance);
  results->prediction = PredictionSectionOf(prediction);
  return std::to_string(prediction.result.runs.size()) + " runs -> esn/prediction.json" +
         CollectivesOfStage("prediction",
                            {prediction.result.imagine_communication_bytes,
                             prediction.result.imagine_communication_seconds},
                            world, results);
}

FeatureArtifacts RunFeaturesOfRun(const ReproduceConfig& config, const RunDataset& dataset,
                                  const RunPlace& place, const Parallelism& parallelism,
                                  const Communicator& world, StageLog& log,
                                  report::Results* results) {
  log.Begin("features", "|Pearson r| over all frames, Ward linkage, cut at tau");
  CommunicationVolume volume;
  const FeatureArtifacts features =
      world.distributed()
          ? RunFeatureStageDistributed(dataset.held.part, dataset.held.plan,
                                       FeatureStageConfigOf(config), parallelism, world, &volume,
                                       SomStageConfigOf(config).algorithm == som::Algorithm::kOnline
                                           ? SomInputsHeld::kEveryRank
                                           : SomInputsHeld::kParts)
          : FeatureStage().Run(*dataset.held.whole, FeatureStageConfigOf(config), parallelism);
  if (place.writes)
    features.Write(place.out / "features", dataset.path.string(), dataset.held.header());
  results->features = FeaturesSectionOf(features);
  results->windows = WindowsSectionOf(features);
  log.End(std::to_string(features.sets.arm_names.size()) + " arm + " +
          std::to_string(features.sets.hand_names.size()) + " hand features, " +
          std::to_string(features.som_inputs.total_windows()) + " windows" +
          CollectivesOfStage("features", volume, world, results));
  return features;
}

SomArtifacts RunSomOfRun(const ReproduceConfig& config, const FeatureArtifacts& features,
                         const RunPlace& place, const Parallelism& parallelism,
                         const Communicator& world, StageLog& log, report::Results* results) {
  log.Begin("som", "A-SOM, H-SOM and the A-SOM grid search");
  CommunicationVolume volume;
  SomArtifacts som = SomStage().Run(features, SomStageConfigOf(config), parallelism);
  volume = FoldVolumeOf(features.som_inputs.share.get());
  if (world.distributed()) {
    WriteSomOutputsOverRanks(som.maps, features.som_inputs, features.sets, som.config,
                             place.provenance, place.out / "som", world, &volume);
  } else if (place.writes) {
    som.Write(place.out / "som", features, place.provenance);
  }
  results->som = SomSectionOf(som);
  log.End("phase purity arm " + std::to_string(som.maps.arm.report.phase_purity) + ", hand " +
          std::to_string(som.maps.hand.report.phase_purity) +
          CollectivesOfStage("som", volume, world, results));
  return som;
}

// The prediction stage's training statistics are gathered in the ESN stage's own pass (under
// mpirun by the rank that runs the unit, when its team is one rank).
// `inputs_volume`: the collectives that made `inputs` (the trial steps), counted here.
EsnArtifacts RunEsnOfRun(const ReproduceOptions& options, const EsnInputs& inputs,
                         const CommunicationVolume& inputs_volume, const EsnGrid& grid,
                         esn::MapWidths widths, const RunPlace& place,
                         const Parallelism& parallelism, const Communicator& world, StageLog& log,
                         report::Results* results) {
  const ReproduceConfig& config = options.config;
  log.Begin("esn", std::to_string(grid.runs.size() * grid.contexts.size()) + " runs");
  const PredictionStatisticsRequest statistics =
      config.prediction ? StatisticsRequestOf(PredictionOptionsOf(config), widths)
                        : PredictionStatisticsRequest{};
  EsnArtifacts esn = EsnStage().Run(inputs, grid, parallelism, options.progress && world.is_root(),
                                    &world, config.prediction ? &statistics : nullptr);
  if (place.writes) esn.Write(place.out / "esn", place.provenance, /*models=*/true);
  results->esn = EsnSectionOf(esn.result);
  if (esn.result.single_trial.present) {
    results->single_trial = SingleTrialSectionOf(esn.result.single_trial);
  }
  const CommunicationVolume volume{
      inputs_volume.bytes + esn.result.encode_communication_bytes + esn.result.communication_bytes,
      inputs_volume.seconds + esn.result.encode_communication_seconds +
          esn.result.communication_seconds};
  log.End("best PRA " + std::to_string(BestPra(esn.result)) +
          CollectivesOfStage("esn", volume, world, results));
  return esn;
}

void PrintRunLine(const ReproduceConfig& config, const fs::path& out,
                  const Parallelism& parallelism, const Communicator& world) {
  std::cerr << "reproduce: preset " << config.preset << ", " << config.trials << " trials, seed "
            << config.seed << ", " << parallelism.num_threads() << " threads";
  if (world.distributed()) std::cerr << " x " << world.size() << " ranks";
  std::cerr << " -> " << out.string() << "\n";
}

}  // namespace

fs::path CachedDatasetPath(const ReproduceConfig& config, const fs::path& cache_dir) {
  const std::string tree = GeneratorSourceTree();
  if (tree.empty()) return {};
  const nlohmann::json key = {{"trials", config.trials},
                              {"seed", config.seed},
                              {"format_version", 1},
                              {"simulator", sim::SimulatorOptionsToJson(config.simulator)},
                              {"source_tree", tree}};
  return cache_dir / ("dataset-" + std::to_string(config.trials) + "-s" +
                      std::to_string(config.seed) + "-" + HashHex(key.dump()) + ".h5");
}

bool LinkLatestRun(const fs::path& out, const fs::path& results) {
  std::error_code error;
  const fs::path root = fs::weakly_canonical(fs::absolute(results), error);
  if (error || !fs::is_directory(root)) return false;
  const fs::path run = fs::weakly_canonical(fs::absolute(out), error);
  if (error) return false;
  const fs::path target = run.lexically_relative(root);
  if (target.empty() || target == "." || *target.begin() == "..") return false;
  const fs::path latest = results / "latest";
  fs::remove(latest, error);
  fs::create_directory_symlink(target, latest, error);
  return !error;
}

nlohmann::json RunReproduce(const ReproduceOptions& options) {
  const auto run_start = StageClock::now();
  const ReproduceConfig& config = options.config;
  const Parallelism parallelism(options.threads);
  const Communicator& world = Communicator::World();
  const bool ranks = world.distributed();
  const bool root = world.is_root();
  const fs::path out = RunDirectoryName(options, world);
  CheckBeforeStages(config);  // before the directory exists: a refused run leaves none
  std::optional<RunDirectory> run_directory;  // the directory's lock, rank 0's
  if (root) run_directory.emplace(out);
  if (root) {
    fs::create_directories(out / "figures");
    PrintRunLine(config, out, parallelism, world);
  }
  report::Results results;
  StageLog log(&results.stage_seconds.emplace(), &results.stage_cpu_seconds.emplace(),
               &results.memory.emplace(), world);

  log.Begin("generate", std::to_string(config.trials) + " trials");
  RunDataset dataset = LoadRunDataset(options, out, parallelism, world);
  const DatasetHeader& header = dataset.held.header();
  results.dataset = DatasetSectionOf(header, dataset.path, dataset.reused);
  results.memory->frame_matrix_bytes = header.frame_count * kColumnCount *
                                       static_cast<std::int64_t>(sizeof(float));
  log.End(std::to_string(header.frame_count) + " frames" +
          (dataset.reused ? ", reused " + dataset.path.string() : ""));
  const nlohmann::json provenance = {{"dataset", dataset.path.string()},
                                     {"git_commit", GitCommit()}};

  const RunPlace place{out, provenance, root};
  const FeatureArtifacts features =
      RunFeaturesOfRun(config, dataset, place, parallelism, world, log, &results);
  const SomArtifacts som = RunSomOfRun(config, features, place, parallelism, world, log, &results);
  const EsnGrid grid = EsnGridOf(config);
  CommunicationVolume esn_inputs_volume;
  const EsnInputs esn_inputs =
      EsnInputsOfRun(dataset, features, som, grid, world, &esn_inputs_volume);
  // The ESN stage's inputs hold every trial's steps: after them only the throughput stage (on
  // its slice) and the snapshots (on the first trial of each action) read frames, one process
  // only, so those trials are copied out and the frame matrix's memory goes back before the
  // ESN stage, which held the run's peak over it.
  std::optional<BenchSlice> bench_slice;
  std::optional<Dataset> snapshot_trials;
  if (!ranks && config.bench) {
    bench_slice =
        MakeBenchSlice(*dataset.held.whole, features, esn_inputs, config.bench_slice_trials);
  }
  if (!ranks && config.snapshots) {
    snapshot_trials =
        SubsetDataset(*dataset.held.whole, FirstTrialOfEachAction(dataset.held.whole->header));
  }
  dataset.held.whole.reset();
  dataset.held.part.frames = RowMatrixXf();
  dataset.held.part.phases = Eigen::VectorXi();
  EsnArtifacts esn = RunEsnOfRun(options, esn_inputs, esn_inputs_volume, grid, MapWidthsOf(som),
                                 place, parallelism, world, log, &results);

  log.Begin("prediction", PredictionStageDescription(config));
  log.End(RunPredictionStageOfRun(config, esn_inputs, grid, som, esn, place, parallelism, world,
                                  &results));
  // Not needed further: their memory back before the next stage.
  esn.result.encoded.reset();
  for (EsnRunResult& run : esn.result.runs) run.prediction.reset();

  // The throughput stage times one process's stages and the snapshots render in one process:
  // under mpirun both are skipped. The throughput stage goes first: its generation forks
  // workers, best done before EGL starts threads.
  log.Begin("throughput", "every stage at 1 and 2 threads, median of " +
                              std::to_string(config.bench_repetitions));
  log.End(ranks ? std::string("skipped under mpirun (it times one process)")
          : !bench_slice
              ? std::string("disabled by the configuration")
              : MeasureThroughput(config,
                                  StageBenchInputsOf(*bench_slice, features, som, grid, config),
                                  options.progress, &results));
  bench_slice.reset();
  log.Begin("snapshots", "one contact sheet per action");
  log.End(ranks              ? std::string("skipped under mpirun (it renders in one process)")
          : !snapshot_trials ? std::string("disabled by the configuration")
                             : WriteSnapshots(config, *snapshot_trials, out));

  log.Begin("report", "results.json, report.md, figures");
  results.memory->peak_over_frame_matrix =
      static_cast<double>(*results.memory->peak_rss_bytes) /
      static_cast<double>(std::max<std::int64_t>(1, *results.memory->frame_matrix_bytes));
  report::RunMeta meta{config.seed, parallelism.num_threads(), config.ToJson(),
                       SecondsSince(run_start)};
  nlohmann::json written;
  if (root) written = WriteReport(meta, out, parallelism, results);
  log.End("wrote " + (out / "results.json").string());
  if (root) LinkLatestRun(out);
  return written;
}

}  // namespace nicobench::pipeline
