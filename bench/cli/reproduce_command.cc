// nicobench reproduce [--preset paper|small] [--config FILE] [--out DIR] [--trials N]
//                     [--seed S] [--threads T] [--no-reuse] [--no-snapshots]
// The whole paper end to end (bench/pipeline/reproduce.h); prints a summary at the end.
// Under mpirun every stage after generate divides its work over the ranks (README, "MPI").
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>

#include "bench/cli/field_options.h"
#include "bench/cli/option_checks.h"
#include "bench/cli/subcommand.h"
#include "bench/pipeline/reproduce_config.h"
#include "bench/pipeline/reproduce.h"
#include "core/common/check.h"
#include "core/distributed/communicator.h"

namespace nicobench::cli {

namespace {

struct ReproduceCliOptions {
  std::string preset = "paper";
  std::string config;
  std::string out;
  std::optional<int> trials;
  std::optional<std::uint64_t> seed;
  int threads = 0;
  bool no_reuse = false;
  bool no_snapshots = false;
};

double Get(const nlohmann::json& j, const nlohmann::json::json_pointer& p) {
  return j.contains(p) && j.at(p).is_number() ? j.at(p).get<double>() : -1.0;
}

void PrintSummary(const nlohmann::json& r) {
  using P = nlohmann::json::json_pointer;
  std::printf("\n%-34s %12s\n", "summary", "value");
  std::printf("%-34s %12.0f\n", "trials", Get(r, P("/dataset/trials")));
  std::printf("%-34s %12.0f\n", "frames", Get(r, P("/dataset/frames")));
  std::printf("%-34s %12.1f\n", "mean frames per trial",
              Get(r, P("/dataset/mean_frames_per_trial")));
  std::printf("%-34s %12.0f\n", "selected features (arm+hand)", Get(r, P("/features/selected")));
  std::printf("%-34s %12.0f\n", "windows", Get(r, P("/windows/total")));
  for (const char* map : {"arm", "hand"}) {
    const std::string m = std::string("/som/") + map;
    std::printf("%-34s %11.1f%%\n", (std::string(map) + " SOM active").c_str(),
                100 * Get(r, P(m + "/active")));
    std::printf("%-34s %11.1f%%\n", (std::string(map) + " SOM phase purity").c_str(),
                100 * Get(r, P(m + "/phase_purity")));
    std::printf("%-34s %11.1f%%\n", (std::string(map) + " SOM grasp purity").c_str(),
                100 * Get(r, P(m + "/grasp_purity")));
  }
  if (r.contains("esn")) {
    for (const auto& run : r["esn"]["runs"]) {
      const std::string name =
          run["run"].get<std::string>() + " " + run["context"].get<std::string>() + " PRA";
      std::printf("%-34s %11.1f%%\n", name.c_str(), 100 * run["pra"].get<double>());
    }
  }
  if (r.contains("stage_seconds")) {
    for (const auto& [stage, seconds] : r["stage_seconds"].items()) {
      std::printf("%-34s %10.1f s\n", (stage + " time").c_str(), seconds.get<double>());
    }
  }
  if (r.contains("stage_cpu_seconds")) {
    for (const auto& [stage, seconds] : r["stage_cpu_seconds"].items()) {
      std::printf("%-34s %10.1f s\n", (stage + " CPU time").c_str(), seconds.get<double>());
    }
  }
  std::printf("%-34s %10.1f s\n", "total wall time", Get(r, P("/meta/wall_seconds")));
}

void RunReproduceCommand(const ReproduceCliOptions& o) {
  pipeline::ReproduceOptions options;
  options.config =
      o.config.empty() ? pipeline::PresetConfig(o.preset) : pipeline::LoadReproduceConfig(o.config);
  if (o.trials) {
    NB_THROW_UNLESS(*o.trials >= 7, "--trials: expected >= 7 (one per action), got " << *o.trials);
    options.config.trials = *o.trials;
  }
  if (o.seed) options.config.seed = *o.seed;
  if (o.no_snapshots) options.config.snapshots = false;
  options.out_dir = o.out;
  options.threads = o.threads;
  options.reuse_dataset = !o.no_reuse;
  const nlohmann::json results = pipeline::RunReproduce(options);
  if (Communicator::World().is_root()) PrintSummary(results);  // rank 0 holds results.json
}

}  // namespace

void AddReproduceCommand(CLI::App& app, CommandContext& /*context*/) {
  auto o = std::make_shared<ReproduceCliOptions>();
  CLI::App* sub = app.add_subcommand("reproduce",
                                     "run the whole paper end to end and write results and report");
  sub->add_option("--preset", o->preset, "paper (4,200 trials) or small (CI-sized)")
      ->check(CLI::IsMember({"paper", "small"}))
      ->capture_default_str();
  // The config file is checked by its reader (a regular file, a size limit, valid keys).
  sub->add_option("--config", o->config, "JSON config file (keys: see results/README.md)");
  sub->add_option("--out", o->out, "output directory (default results/runs/<UTC>-<commit>/)");
  namespace limits = pipeline::limits;
  sub->add_option("--trials", o->trials, "number of trials (overrides the preset)")
      ->check(IntegerIn(limits::kMinReproduceTrials, limits::kMaxTrials));
  sub->add_option("--seed", o->seed, "run seed (overrides the preset)")
      ->check(IntegerIn(0, limits::kMaxSeed));
  sub->add_option("--threads", o->threads, "threads and generator workers (0 = all cores)")
      ->check(IntegerIn(0, limits::kMaxThreads))
      ->capture_default_str();
  sub->add_flag("--no-reuse", o->no_reuse, "always regenerate the dataset");
  sub->add_flag("--no-snapshots", o->no_snapshots, "skip the EGL contact sheets");
  sub->callback([o] { WithFieldOptions({{"preset", "--preset"}}, [&] { RunReproduceCommand(*o); }); });
}

}  // namespace nicobench::cli
