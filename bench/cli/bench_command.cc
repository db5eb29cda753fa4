// nicobench bench --dataset FILE [--preset paper|small | --config FILE] [--repetitions R]
//                 [--threads-list 1,2] [--stages LIST] [--out DIR | --into FILE] [--seed S]
//                 [--no-warmup] [--generate-trials 56] [--no-peaks] [--slice-trials 588]
// Runs the stages of the configuration once, untimed, on the dataset, then times them at
// each thread count on the dataset's first --slice-trials trials with those artifacts
// (bench/pipeline/bench_slice.h, stage_bench.h; 0: every trial), prints a table and
// writes `throughput`, `scaling`, `throughput_config`, `machine_peaks` and `peak_fractions`
// to DIR/results.json (default results/runs/bench-<UTC>/), or merges them into an existing
// results.json (--into). --no-warmup, --generate-trials N and --no-peaks trade the
// measurement's completeness for time (the defaults measure everything).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bench/cli/field_options.h"
#include "bench/cli/option_checks.h"
#include "bench/cli/subcommand.h"
#include "bench/pipeline/reproduce_config.h"
#include "bench/pipeline/stage_configs.h"
#include "bench/pipeline/stopwatch.h"
#include "bench/report/results_document.h"
#include "bench/report/results_schema.h"
#include "core/common/check.h"
#include "core/common/output_file.h"
#include "core/common/run_directory.h"
#include "datasets/dataset_io.h"

namespace nicobench::cli {

namespace {

struct BenchArgs {
  std::string dataset;
  std::string preset = "paper";
  std::string config;
  int repetitions = 3;
  std::vector<int> threads_list = {1, 2};
  std::vector<std::string> stages = pipeline::BenchStageNames();
  std::string out;
  std::string into;
  std::optional<std::uint64_t> seed;
  bool warmup = true;
  int generate_trials = 56;
  bool peaks = true;
  int slice_trials = pipeline::ReproduceConfig().bench_slice_trials;
};

// "2026-12-14T23:40:00Z" -> "20261214T234000Z" (no ':' in directory names).
std::string CompactUtc() {
  std::string stamp;
  for (const char c : report::UtcTimestamp()) {
    if (c != '-' && c != ':') stamp += c;
  }
  return stamp;
}

// `document` with the measurements' three sections (its other keys kept as they are).
void PutMeasurements(const pipeline::StageBenchResult& result, nlohmann::json* document) {
  report::Results measured;
  pipeline::PutMeasurements(result, &measured);
  const nlohmann::json sections = report::ToJson(measured);
  for (const auto& [key, section] : sections.items()) (*document)[key] = section;
}

// The existing results.json of --into, checked before any work is done.
nlohmann::json ReadInto(const std::string& into) {
  NB_THROW_UNLESS(std::filesystem::is_regular_file(into),
                  "--into: expected an existing results.json, got '" << into << "'");
  nlohmann::json document = report::ReadJsonFile(into);
  NB_THROW_UNLESS(document.is_object(),
                  into << ": expected a JSON object (results.json), got " << document.type_name());
  return document;
}

void RunBench(const BenchArgs& args) {
  const auto start = pipeline::StageClock::now();
  // Every option is checked before the dataset is read.
  pipeline::StageBenchOptions options;
  options.stages = pipeline::OrderedBenchStages(args.stages);
  options.threads_list.clear();
  for (const int t : args.threads_list) {
    if (std::find(options.threads_list.begin(), options.threads_list.end(), t) ==
        options.threads_list.end()) {
      options.threads_list.push_back(t);
    }
  }
  options.repetitions = args.repetitions;
  options.warmup = args.warmup;
  options.generate_trials = args.generate_trials;
  options.machine_peaks = args.peaks;
  NB_THROW_UNLESS(args.out.empty() || args.into.empty(),
                  "--out and --into: expected at most one of them, got both");
  pipeline::ReproduceConfig config = args.config.empty()
                                         ? pipeline::PresetConfig(args.preset)
                                         : pipeline::LoadReproduceConfig(args.config);
  nlohmann::json document = args.into.empty() ? nlohmann::json::object() : ReadInto(args.into);
  NB_THROW_UNLESS(std::filesystem::is_regular_file(args.dataset),
                  "--dataset: expected an existing dataset file, got '" << args.dataset << "'");
  // The output is checked before the work, not after it.
  if (!args.out.empty()) RequireDirectoryOrAbsent(args.out, "--out");

  const Dataset dataset = ReadDataset(args.dataset);
  config.seed = args.seed.value_or(dataset.header.seed);
  std::cerr << "bench: " << dataset.frames.rows() << " frames, " << dataset.header.trial_count()
            << " trials, preset " << config.preset << "; " << options.repetitions
            << " repetitions per stage and thread count\n";
  const Parallelism all(
      *std::max_element(options.threads_list.begin(), options.threads_list.end()));
  const pipeline::BenchArtifacts artifacts = pipeline::PrepareBenchArtifacts(dataset, config, all);
  const pipeline::BenchSlice slice =
      pipeline::MakeBenchSlice(dataset, artifacts.features, artifacts.esn, args.slice_trials);
  std::cerr << "bench: the slice: trials 0.." << slice.trials - 1 << " of " << slice.run_trials
            << ", " << slice.dataset.header.frame_count << " frames, " << slice.windows.size()
            << " SOM windows\n";
  const pipeline::StageBenchResult result =
      pipeline::RunStageBench(pipeline::StageBenchInputsOf(slice, artifacts.features, artifacts.som,
                                                           artifacts.grid, config),
                              options);
  std::cout << pipeline::StageBenchTable(result, options.threads_list);
  PutMeasurements(result, &document);

  std::filesystem::path written;
  if (!args.into.empty()) {
    written = args.into;
    WriteFileAtomically(written, document.dump(2) + "\n");
  } else {
    const std::filesystem::path dir =
        args.out.empty() ? std::filesystem::path("results/runs/bench-" + CompactUtc())
                         : std::filesystem::path(args.out);
    report::RunMeta meta;
    meta.seed = config.seed;
    meta.threads = all.num_threads();
    meta.config = {{"command", "bench"},
                   {"dataset", args.dataset},
                   {"repetitions", options.repetitions},
                   {"threads_list", options.threads_list},
                   {"stages", options.stages},
                   {"slice_trials", args.slice_trials},
                   {"stage_config", config.ToJson()},
                   {"setup_seconds", result.setup_seconds}};
    for (const auto& [stage, why] : result.skipped) meta.config["skipped"][stage] = why;
    meta.wall_seconds = pipeline::SecondsSince(start);
    written = dir / "results.json";
    report::WriteResultsJson(written, document, meta);
  }
  std::cout << "bench: wrote " << written.string() << "\n";
}

}  // namespace

void AddBenchCommand(CLI::App& app, CommandContext& /*context*/) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* sub =
      app.add_subcommand("bench", "time every stage at 1 and 2 threads and report speed-ups");
  sub->add_option("--dataset", args->dataset, "dataset HDF5 file (from generate)")->required();
  auto* preset =
      sub->add_option("--preset", args->preset, "configuration of the stages: paper or small")
          ->check(CLI::IsMember({"paper", "small"}))
          ->capture_default_str();
  sub->add_option("--config", args->config, "JSON config file, as for reproduce")->excludes(preset);
  sub->add_option("--repetitions", args->repetitions,
                  "timed repetitions per stage and thread count (median reported)")
      ->check(IntegerIn(1, pipeline::limits::kMaxRepetitions))
      ->capture_default_str();
  sub->add_option("--threads-list", args->threads_list, "comma-separated thread counts")
      ->delimiter(',')
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  sub->add_option("--stages", args->stages, "comma-separated stages")
      ->delimiter(',')
      ->check(CLI::IsMember(pipeline::BenchStageNames()))
      ->capture_default_str();
  sub->add_option("--out", args->out,
                  "output directory for results.json (default results/runs/bench-<UTC>/)");
  sub->add_option("--into", args->into,
                  "merge the measurements into this existing results.json instead");
  sub->add_option("--seed", args->seed, "seed (default: the dataset's seed)")
      ->check(IntegerIn(0, pipeline::limits::kMaxSeed));
  sub->add_flag("!--no-warmup", args->warmup,
                "no untimed warm-up call before each stage's repetitions");
  sub->add_option("--generate-trials", args->generate_trials,
                  "trials simulated per generate repetition")
      ->check(IntegerIn(14, 4200))
      ->capture_default_str();
  sub->add_option("--slice-trials", args->slice_trials,
                  "the dataset's first trials the stages are timed on (0: every trial)")
      ->check(IntegerIn(0, pipeline::limits::kMaxTrials))
      ->capture_default_str();
  sub->add_flag("!--no-peaks", args->peaks,
                "skip the machine peaks (SGEMM, DGEMM, triad) and the share of each stage");
  sub->callback([args] {
    WithFieldOptions({{"preset", "--preset"},
                      {"repetitions", "--repetitions"},
                      {"threads_list", "--threads-list"},
                      {"stages", "--stages"}},
                     [&] { RunBench(*args); });
  });
}

}  // namespace nicobench::cli
