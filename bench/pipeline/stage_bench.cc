#include "bench/pipeline/stage_bench.h"

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>

#include "bench/pipeline/stopwatch.h"
#include "core/common/check.h"
#include "core/common/interrupt_cleanup.h"
#include "core/common/parallelism.h"
#include "core/esn/reservoir.h"
#include "core/esn/ridge_readout.h"
#include "core/esn/state_collection.h"
#include "core/features/correlation.h"
#include "core/som/bmu_search.h"
#include "sim/generator/generator.h"
#include "sim/model/robot_model.h"
#include "sim/render/egl_context.h"
#include "sim/render/robot_scene.h"
#include "sim/render/trial_snapshots.h"

namespace nicobench::pipeline {

namespace {

// The fewest generate trials: below, the fork of a process holding the dataset and the last
// trial's tail dominate the 2-worker time (14 trials gave 1.56x where the full run gives
// 1.89x).
constexpr int kMinGenerateTrials = 14;
constexpr int kRidgeTrials = 64;
constexpr int kSnapshotFrames = 30;

// The work one timed call did (in the stage's unit times seconds) and the seconds that
// count (a stage may time only part of the call).
struct Timed {
  double work = 0.0;
  double seconds = 0.0;
};

struct BenchSpec {
  std::string name;
  std::string unit;
  std::function<Timed(const Parallelism&)> call;
  bool scales = true;  // false: measured at 1 thread only
  // The machine peak that bounds the stage (empty: none) and the stage's unit in the
  // peak's unit (GFLOP or GB per counted item).
  std::string peak;
  double per_unit_in_peak_unit = 0.0;
};

bool Wants(const StageBenchOptions& o, const std::string& stage) {
  return std::find(o.stages.begin(), o.stages.end(), stage) != o.stages.end();
}

std::string JoinNames(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& n : names) text += (text.empty() ? "" : ",") + n;
  return text;
}

// The run's grid reduced to one run (its single-trial run) and ctx-no.
EsnGrid SingleRunGrid(const EsnGrid& grid) {
  EsnGrid one = grid;
  one.contexts = {esn::Context::kNone};
  one.runs.clear();
  for (const EsnRunSpec& run : grid.runs) {
    if (run.name == grid.single_trial_run) one.runs.push_back(run);
  }
  if (one.runs.empty()) one.runs.push_back(grid.runs.front());
  one.single_trial_run = one.runs.front().name;
  return one;
}

const EsnRunSpec& LargestRun(const EsnGrid& grid) {
  NB_THROW_UNLESS(!grid.runs.empty(), "esn grid: expected at least one run");
  return *std::max_element(grid.runs.begin(), grid.runs.end(),
                           [](const EsnRunSpec& a, const EsnRunSpec& b) {
                             return a.reservoir.units < b.reservoir.units;
                           });
}

// X^T X of the largest run's reservoir driven by the raw arm features: real states; the
// solve's cost depends only on N and C.
esn::RidgeAccumulator RidgeStatistics(const StageBenchInputs& in, const Parallelism& all) {
  const EsnRunSpec& spec = LargestRun(in.grid);
  const int dims = static_cast<int>(in.slice->esn.layout.arm.size());
  const esn::Reservoir reservoir = esn::Reservoir::Create(spec.reservoir, dims);
  std::vector<esn::SequenceRef> refs;
  const std::size_t count = std::min<std::size_t>(in.slice->esn.trials.size(), kRidgeTrials);
  for (std::size_t i = 0; i < count; ++i) {
    refs.push_back({&in.slice->esn.trials[i].arm, &in.slice->esn.trials[i].phase});
  }
  esn::LockstepOptions options;
  options.warmup_steps = in.grid.warmup_steps;
  esn::RidgeAccumulator statistics = esn::CollectRidgeStatistics(
      reservoir, refs, kPhaseCount, in.grid.readout_bias, options, all);
  statistics.Flush();
  NB_THROW_UNLESS(statistics.samples() > 0,
                  "dataset: expected trials longer than the ESN warm-up for the ridge stage");
  return statistics;
}

// The A-SOM's distance product per window: 2 K d FLOP (||w||^2 - 2 W x, the GEMM that
// dominates both the BMU search and each batch epoch), in GFLOP.
double GemmGigaflopsPerSample(const StageBenchInputs& in) {
  const SomStageOptions& c = in.som->config;
  return 2.0 * c.arm_rows * c.arm_cols * static_cast<double>(in.slice->arm.rows()) / 1e9;
}

// One training step of the esn measurement's run: the reservoir product (2 nnz(W_res) +
// 2 N D, float) and the step's rank-1 share of X^T X ((N + 1)^2 FLOP as a SYRK, double),
// in GFLOP; set against the DGEMM peak, the X^T X being the larger part from N ~ 100 up.
double EsnGigaflopsPerStep(const EsnGrid& one, const StageBenchInputs& in) {
  const esn::ReservoirConfig& r = one.runs.front().reservoir;
  const double n = r.units;
  const double d =
      static_cast<double>(in.slice->esn.layout.arm.size() + in.slice->esn.layout.hand.size());
  return (2.0 * r.connectivity * n * n + 2.0 * n * d + (n + 1.0) * (n + 1.0)) / 1e9;
}

BenchSpec GenerateSpec(const StageBenchInputs& in, int trials) {
  const std::uint64_t seed = in.seed;
  return {"generate", "frames/s", [seed, trials](const Parallelism& p) {
            const std::filesystem::path scratch =
                std::filesystem::temp_directory_path() /
                ("nicobench_bench_generate_" + std::to_string(getpid()) + ".h5");
            // An interrupt after the dataset's rename removes the finished scratch too.
            const ScopedTemporaryPath scratch_registration(scratch);
            sim::GenerateOptions generate;
            generate.trials = trials;
            generate.seed = seed;
            generate.workers = p.num_threads();
            generate.progress = false;
            const sim::GenerationStats stats =
                sim::GenerateDataset(sim::DefaultRobotModel(), generate, scratch);
            std::filesystem::remove(scratch);
            NB_DEMAND(stats.trials == trials);
            return Timed{static_cast<double>(stats.frames), stats.wall_seconds};
          },
          true, "", 0.0};  // simulation: no bounding peak
}

BenchSpec CorrelationSpec(const StageBenchInputs& in) {
  return {"correlation",
          "GB/s",
          [&in](const Parallelism& p) {
            const auto frames = in.slice->dataset.FrameColumns();
            const FeatureAnalysis a = AnalyseFeatures(frames, in.features->config.tau, p);
            NB_DEMAND(a.correlation.frames == frames.cols());
            return Timed{static_cast<double>(a.candidate_columns.size()) *
                             static_cast<double>(frames.cols()) * sizeof(float) / 1e9,
                         a.correlation_seconds};
          },
          true,
          "triad",
          1.0};
}

BenchSpec SomSpec(const StageBenchInputs& in) {
  return {"som",
          "samples/s",
          [&in](const Parallelism& p) {
            const BenchSlice& s = *in.slice;
            const SomStageOptions& config = in.som->config;
            const TrainedMap map = TrainSomMap("arm", s.arm, config.arm_rows, config.arm_cols,
                                               config, WindowLabels(s.windows), p);
            NB_DEMAND(map.trained.map.codebook().cols() == config.arm_rows * config.arm_cols);
            return Timed{static_cast<double>(s.arm.cols()) * config.epochs, map.train_seconds};
          },
          true,
          "sgemm",
          GemmGigaflopsPerSample(in)};
}

BenchSpec SomBmuSpec(const StageBenchInputs& in) {
  return {"som_bmu",
          "samples/s",
          [&in](const Parallelism& p) {
            const MatrixXf& arm = in.slice->arm;
            const auto start = StageClock::now();
            const som::BmuResult bmus = som::FindBmus(in.som->maps.arm.trained.map, arm, p);
            const double seconds = SecondsSince(start);
            NB_DEMAND(bmus.bmu.size() == arm.cols());
            return Timed{static_cast<double>(arm.cols()), seconds};
          },
          true,
          "sgemm",
          GemmGigaflopsPerSample(in)};
}

// What the esn measurement's training pass reads, made once as EsnStage makes it: the
// split, the BMU-encoded ctx-no inputs of the training trials and the run's reservoir.
struct EsnTrainingPass {
  EncodedTrials encoded;
  std::unique_ptr<esn::InputEncoder> encoder;
  std::unique_ptr<ContextInputs> inputs;
  std::vector<esn::SequenceRef> train;
  std::unique_ptr<esn::Reservoir> reservoir;
  esn::LockstepOptions lockstep;
  bool bias = true;
};

std::shared_ptr<const EsnTrainingPass> MakeEsnTrainingPass(const EsnGrid& one,
                                                           const EsnInputs& in,
                                                           const Parallelism& all) {
  auto pass = std::make_shared<EsnTrainingPass>();
  std::vector<int> actions;
  for (const esn::RawTrialSteps& t : in.trials) actions.push_back(t.action);
  const esn::TrialSplit split = esn::StratifiedSplit(actions, one.train_fraction, one.seed);
  NB_THROW_UNLESS(!split.train.empty(), "esn: the split left no training trial");
  pass->encoder = std::make_unique<esn::InputEncoder>(
      in.arm, in.hand, esn::FitDistanceNormaliser(in.trials, split.train), one.input, in.combined);
  const esn::InputEncoder& encoder = *pass->encoder;
  const esn::Context context = one.contexts.front();
  pass->encoded = EncodeTrials(in.trials, encoder, all);
  pass->inputs = std::make_unique<ContextInputs>(pass->encoded, encoder, context);
  for (int i : split.train) pass->train.push_back((*pass->inputs)[i]);
  const EsnRunSpec& spec = one.runs.front();
  pass->reservoir = std::make_unique<esn::Reservoir>(
      spec.reservoir, esn::MakeReservoirMatrix(spec.reservoir).cast<float>(),
      esn::MakeInputMatrix(spec.reservoir, encoder.dims(context)));
  pass->lockstep.warmup_steps = one.warmup_steps;
  pass->lockstep.batch_size = one.batch_size;
  pass->bias = one.readout_bias;
  return pass;
}

// Times EsnStage's training pass (states + X^T X, the part its seconds_train times) of the
// single-trial run and ctx-no; the encoding and the reservoir are made once in the setup,
// not per repetition.
BenchSpec EsnSpec(const StageBenchInputs& in, const Parallelism& all) {
  const EsnGrid one = SingleRunGrid(in.grid);
  auto pass = MakeEsnTrainingPass(one, in.slice->esn, all);
  return {"esn",
          "steps/s",
          [pass](const Parallelism& p) {
            const auto start = StageClock::now();
            esn::RidgeAccumulator acc = esn::CollectRidgeStatistics(
                *pass->reservoir, pass->train, kPhaseCount, pass->bias, pass->lockstep, p);
            acc.Flush();
            const double seconds = SecondsSince(start);
            NB_DEMAND(acc.samples() > 0);
            return Timed{static_cast<double>(acc.samples()), seconds};
          },
          true,
          pass->lockstep.xtx_precision == esn::XtxPrecision::kMixed ? "sgemm" : "dgemm",
          EsnGigaflopsPerStep(one, in)};
}

BenchSpec RidgeSpec(const StageBenchInputs& in, const Parallelism& all) {
  auto statistics = std::make_shared<const esn::RidgeAccumulator>(RidgeStatistics(in, all));
  const double lambda = LargestRun(in.grid).lambda;
  return {"ridge", "GFLOP/s", [statistics, lambda](const Parallelism&) {
            // The solve flushes its argument: time it on a copy.
            esn::RidgeAccumulator copy = *statistics;
            const auto start = StageClock::now();
            const esn::RidgeReadout readout = esn::SolveRidge(copy, lambda);
            const double seconds = SecondsSince(start);
            NB_DEMAND(readout.w_out().allFinite());
            return Timed{RidgeSolveFlops(copy.features(), kPhaseCount) / 1e9, seconds};
          },
          true, "dgemm", 1.0};
}

// The renderer starts on the first call (after the generator has forked its workers).
struct Renderer {
  std::unique_ptr<render::EglContext> egl;
  std::unique_ptr<render::TrialSnapshots> snapshots;
};

BenchSpec SnapshotSpec(const StageBenchInputs& in) {
  auto renderer = std::make_shared<Renderer>();
  return {"snapshots", "frames/s",
          [&in, renderer](const Parallelism&) {
            if (!renderer->snapshots) {
              renderer->egl = std::make_unique<render::EglContext>();
              renderer->snapshots = std::make_unique<render::TrialSnapshots>(
                  *renderer->egl, sim::DefaultRobotModel(),
                  render::RenderOptions{.width = in.snapshot_width, .height = in.snapshot_height});
            }
            const Dataset& dataset = in.slice->dataset;
            const render::Camera camera =
                render::WorkspaceCamera(sim::DefaultRobotModel(), in.snapshot_camera);
            // 30 consecutive frames, continuing into the next trials if needed.
            std::int64_t position = 0;
            int frame = 0;
            const auto start = StageClock::now();
            for (int k = 0; k < kSnapshotFrames; ++k) {
              while (frame >= dataset.header.trials[position].length) {
                frame = 0;
                position = (position + 1) % dataset.header.trial_count();
              }
              const render::Image image =
                  renderer->snapshots->RenderFrame(dataset, position, frame++, camera);
              NB_DEMAND(image.width == in.snapshot_width);
            }
            return Timed{static_cast<double>(kSnapshotFrames), SecondsSince(start)};
          },
          /*scales=*/false, "", 0.0};
}

// One registered (stage, threads) measurement and what went wrong in it, if anything.
struct Registered {
  const BenchSpec* spec = nullptr;
  int threads = 1;
  std::exception_ptr error;
  bool egl_missing = false;
  std::string egl_why;
  double wall_seconds = 0.0;  // the warm-up, the repetitions and what they do untimed
};

void Register(Registered* r, int repetitions, bool warmup) {
  auto warmed = std::make_shared<bool>(!warmup);
  const std::string name = r->spec->name + "/threads:" + std::to_string(r->threads);
  benchmark::RegisterBenchmark(name.c_str(),
                               [r, warmed](benchmark::State& state) {
                                 const Parallelism p(r->threads);
                                 const auto call_start = StageClock::now();
                                 try {
                                   if (!*warmed) r->spec->call(p);  // untimed warm-up
                                   *warmed = true;
                                   for (auto _ : state) {
                                     const Timed t = r->spec->call(p);
                                     NB_DEMAND(t.seconds > 0.0);
                                     state.SetIterationTime(t.seconds);
                                     state.counters["rate"] = t.work / t.seconds;
                                   }
                                 } catch (const render::EglUnavailableError& e) {
                                   r->egl_missing = true;
                                   r->egl_why = e.what();
                                   state.SkipWithError(e.what());
                                 } catch (...) {
                                   r->error = std::current_exception();
                                   state.SkipWithError("exception");
                                 }
                                 r->wall_seconds += SecondsSince(call_start);
                               })
      ->UseManualTime()
      ->Iterations(1)
      ->Repetitions(repetitions)
      ->Unit(benchmark::kSecond);
}

// Google Benchmark's JSON report of every registered measurement.
nlohmann::json RunRegistered() {
  std::ostringstream out, errors;
  benchmark::JSONReporter reporter;
  reporter.SetOutputStream(&out);
  reporter.SetErrorStream(&errors);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::ClearRegisteredBenchmarks();
  return nlohmann::json::parse(out.str());
}

// The measurement of registration `index` from the report: every repetition's rate and
// seconds, and the median aggregate (the single rate when there is one repetition).
StageMeasurement MeasurementOf(const nlohmann::json& report, const Registered& r, int index) {
  StageMeasurement m{r.spec->name, r.spec->unit, r.threads, 0.0, {}, {}, r.wall_seconds, "", -1.0};
  bool has_median = false;
  for (const nlohmann::json& b : report.at("benchmarks")) {
    if (b.at("family_index").get<int>() != index) continue;
    if (b.at("run_type") == "iteration") {
      m.values.push_back(b.at("rate").get<double>());
      m.seconds.push_back(b.at("real_time").get<double>());
    } else if (b.value("aggregate_name", "") == "median") {
      m.value = b.at("rate").get<double>();
      has_median = true;
    }
  }
  NB_DEMAND(!m.values.empty());
  if (!has_median) m.value = m.values.front();
  return m;
}

std::vector<BenchSpec> MakeSpecs(const StageBenchInputs& in, const StageBenchOptions& options,
                                 const Parallelism& all) {
  std::vector<BenchSpec> specs;
  if (Wants(options, "generate")) specs.push_back(GenerateSpec(in, options.generate_trials));
  if (Wants(options, "correlation")) specs.push_back(CorrelationSpec(in));
  if (Wants(options, "som")) specs.push_back(SomSpec(in));
  if (Wants(options, "som_bmu")) specs.push_back(SomBmuSpec(in));
  if (Wants(options, "esn")) specs.push_back(EsnSpec(in, all));
  if (Wants(options, "ridge")) specs.push_back(RidgeSpec(in, all));
  if (Wants(options, "snapshots")) specs.push_back(SnapshotSpec(in));
  return specs;
}

void PrintMeasurement(const StageMeasurement& m) {
  std::vector<double> seconds = m.seconds;
  std::sort(seconds.begin(), seconds.end());
  std::cerr << "bench: " << m.stage << " at " << m.threads << " thread"
            << (m.threads == 1 ? "" : "s") << ": " << m.value << " " << m.unit << " (median of "
            << m.values.size() << ", " << seconds[seconds.size() / 2] << " s each, "
            << m.wall_seconds << " s in all)\n";
}

}  // namespace

const std::vector<std::string>& BenchStageNames() {
  static const std::vector<std::string> names = {"generate", "correlation", "som",      "som_bmu",
                                                 "esn",      "ridge",       "snapshots"};
  return names;
}

std::vector<std::string> OrderedBenchStages(const std::vector<std::string>& stages) {
  const std::vector<std::string>& known = BenchStageNames();
  for (const std::string& s : stages) {
    NB_THROW_UNLESS(std::find(known.begin(), known.end(), s) != known.end(),
                    "stages: expected names from " << JoinNames(known) << ", got '" << s << "'");
  }
  std::vector<std::string> ordered;
  for (const std::string& name : known) {
    if (std::find(stages.begin(), stages.end(), name) != stages.end()) ordered.push_back(name);
  }
  return ordered;
}

double RidgeSolveFlops(double n, double c) { return n * n * n / 3.0 + 2.0 * n * n * c; }

report::ThroughputConfig StageBenchConfig(const StageBenchInputs& in) {
  const FeatureStageConfig& f = in.features->config;
  const SomStageOptions& s = in.som->config;
  const EsnGrid one = SingleRunGrid(in.grid);
  const EsnRunSpec& largest = LargestRun(in.grid);
  report::ThroughputConfig config;
  config.tau = f.tau;
  config.windows = {.length = f.windows.width, .stride = f.windows.stride};
  config.som = {.arm = report::ThroughputConfig::Grid{s.arm_rows, s.arm_cols},
                .hand = report::ThroughputConfig::Grid{s.hand_rows, s.hand_cols},
                .epochs = s.epochs};
  config.esn = {.run = one.runs.front().name,
                .context = std::string(esn::ContextName(one.contexts.front())),
                .stride = one.stride,
                .warmup_steps = one.warmup_steps};
  config.ridge = {.run = largest.name, .N = largest.reservoir.units};
  config.slice = {.trials = in.slice->trials,
                  .run_trials = in.slice->run_trials,
                  .frames = in.slice->dataset.header.frame_count,
                  .windows = static_cast<std::int64_t>(in.slice->windows.size())};
  return config;
}

StageBenchResult RunStageBench(const StageBenchInputs& in, const StageBenchOptions& options) {
  NB_THROW_UNLESS(options.repetitions >= 1,
                  "repetitions: expected at least 1, got " << options.repetitions);
  NB_THROW_UNLESS(
      options.generate_repetitions >= 0,
      "generate repetitions: expected at least 0, got " << options.generate_repetitions);
  NB_THROW_UNLESS(!options.threads_list.empty(), "threads_list: expected at least one thread count");
  NB_THROW_UNLESS(options.generate_trials >= kMinGenerateTrials,
                  "generate trials: expected at least " << kMinGenerateTrials << ", got "
                                                        << options.generate_trials);
  NB_DEMAND(in.slice && in.features && in.som);
  NB_THROW_UNLESS(
      in.slice->dataset.frames.rows() >= 2,
      "dataset: expected at least 2 frames in the slice, got " << in.slice->dataset.frames.rows());
  StageBenchResult result;
  result.config = StageBenchConfig(in);
  const Parallelism all(
      *std::max_element(options.threads_list.begin(), options.threads_list.end()));
  const auto setup_start = StageClock::now();
  StageBenchOptions ordered = options;
  ordered.stages = OrderedBenchStages(options.stages);
  const std::vector<BenchSpec> specs = MakeSpecs(in, ordered, all);
  result.setup_seconds = SecondsSince(setup_start);

  std::vector<std::unique_ptr<Registered>> registered;
  benchmark::ClearRegisteredBenchmarks();
  for (const BenchSpec& spec : specs) {
    for (const int threads : spec.scales ? options.threads_list : std::vector<int>{1}) {
      registered.push_back(std::make_unique<Registered>());
      registered.back()->spec = &spec;
      registered.back()->threads = threads;
      const bool generate = spec.name == "generate" && options.generate_repetitions > 0;
      Register(registered.back().get(),
               generate ? options.generate_repetitions : options.repetitions, options.warmup);
    }
  }
  const nlohmann::json report = registered.empty() ? nlohmann::json() : RunRegistered();
  for (std::size_t k = 0; k < registered.size(); ++k) {
    const Registered& r = *registered[k];
    if (r.error) std::rethrow_exception(r.error);
    if (r.egl_missing) {
      result.skipped[r.spec->name] = r.egl_why;
      continue;
    }
    result.throughput.push_back(MeasurementOf(report, r, static_cast<int>(k)));
    result.throughput.back().peak = r.spec->peak;
    if (options.show_progress) PrintMeasurement(result.throughput.back());
  }
  if (options.machine_peaks) {
    MachinePeakOptions peak_options = options.peak_options;
    peak_options.threads_list = options.threads_list;
    const auto peaks_start = StageClock::now();
    result.peaks = MeasureMachinePeaks(peak_options);
    result.peaks_seconds = SecondsSince(peaks_start);
    for (std::size_t k = 0; k < result.throughput.size(); ++k) {
      StageMeasurement& m = result.throughput[k];
      const BenchSpec* spec = nullptr;
      for (const BenchSpec& candidate : specs) {
        if (candidate.name == m.stage) spec = &candidate;
      }
      if (spec == nullptr || spec->peak.empty()) continue;
      const double peak = PeakOf(result.peaks, spec->peak, m.threads);
      if (peak > 0.0) m.peak_fraction = m.value * spec->per_unit_in_peak_unit / peak;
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

void PutMeasurements(const StageBenchResult& result, report::Results* results) {
  std::vector<report::ThroughputEntry>& entries = results->throughput.emplace();
  for (const StageMeasurement& m : result.throughput) {
    entries.push_back({.stage = m.stage,
                       .threads = m.threads,
                       .unit = m.unit,
                       .value = m.value,
                       .repetitions = static_cast<int>(m.values.size()),
                       .values = m.values,
                       .seconds = m.seconds,
                       .wall_seconds = m.wall_seconds});
  }
  results->scaling = result.scaling;
  results->throughput_config = result.config;
  results->throughput_config->setup_seconds = result.setup_seconds;
  if (!result.peaks.empty()) results->throughput_config->peaks_seconds = result.peaks_seconds;
  if (result.peaks.empty()) return;
  std::vector<report::MachinePeakEntry>& peaks = results->machine_peaks.emplace();
  for (const PeakMeasurement& p : result.peaks) {
    peaks.push_back({.kernel = p.kernel,
                     .threads = p.threads,
                     .unit = p.unit,
                     .value = p.value,
                     .size = p.size});
  }
  std::vector<report::PeakFractionEntry>& fractions = results->peak_fractions.emplace();
  for (const StageMeasurement& m : result.throughput) {
    if (m.peak_fraction < 0.0) continue;
    fractions.push_back(
        {.stage = m.stage, .threads = m.threads, .peak = m.peak, .value = m.peak_fraction});
  }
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
  if (result.peaks.empty()) return out.str();
  out << "\nmachine peaks (best of the repetitions):\n";
  for (const PeakMeasurement& p : result.peaks) {
    std::snprintf(cell, sizeof(cell), "  %-6s %d thread%s %9.1f %s\n", p.kernel.c_str(),
                  p.threads, p.threads == 1 ? " " : "s", p.value, p.unit.c_str());
    out << cell;
  }
  out << "share of the peak:\n";
  for (const StageMeasurement& m : result.throughput) {
    if (m.peak_fraction < 0.0) continue;
    std::snprintf(cell, sizeof(cell), "  %-12s %d thread%s %6.1f %% of %s\n", m.stage.c_str(),
                  m.threads, m.threads == 1 ? " " : "s", 100.0 * m.peak_fraction, m.peak.c_str());
    out << cell;
  }
  return out.str();
}

}  // namespace nicobench::pipeline
