// nicobench study [--seeds K] [--ablations LIST|all|none] [--preset paper|small]
//                 [--config FILE] [--out DIR] [--threads T]
// The stages over K seeds on two axes (data, model) plus the ablations; intervals and the
// paper's claims as paired comparisons (bench/study/study.h). Under mpirun the units are
// dealt out over the ranks and rank 0 writes the study.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>

#include "bench/cli/option_checks.h"
#include "bench/cli/subcommand.h"
#include "bench/pipeline/reproduce_config.h"
#include "bench/study/study.h"
#include "core/common/check.h"
#include "core/distributed/communicator.h"

namespace nicobench::cli {

namespace {

struct StudyCliOptions {
  int seeds = 5;
  std::string ablations = "all";
  std::string preset = "paper";
  std::string config;
  std::string out;
  int threads = 0;
  int stop_after_units = 0;
};

void PrintVerdicts(const nlohmann::json& study) {
  std::printf("\n%-58s %-26s %-26s\n", "claim (a - b)", "data seeds", "model seeds");
  for (const auto& c : study["claims"]) {
    auto cell = [](const nlohmann::json& axis) {
      if (axis.is_null()) return std::string("n/a");
      char buffer[64];
      std::snprintf(buffer, sizeof buffer, "%+.2f ", 100.0 * axis["mean"].get<double>());
      return buffer + axis["verdict"].get<std::string>();
    };
    const std::string name =
        std::to_string(c["claim"].get<int>()) + ". " + c["comparison"].get<std::string>();
    std::printf("%-58s %-26s %-26s\n", name.c_str(), cell(c["data"]).c_str(),
                cell(c["model"]).c_str());
  }
}

void RunStudyCommand(const StudyCliOptions& o) {
  study::StudyOptions options;
  options.config =
      o.config.empty() ? pipeline::PresetConfig(o.preset) : pipeline::LoadReproduceConfig(o.config);
  options.seeds = o.seeds;
  options.ablations = study::ParseAblationList(o.ablations);
  options.out_dir = o.out;
  options.threads = o.threads;
  options.stop_after_units = o.stop_after_units;
  const nlohmann::json result = study::RunStudy(options, &Communicator::World());
  if (!result.is_null()) PrintVerdicts(result);
}

}  // namespace

void AddStudyCommand(CLI::App& app, CommandContext& /*context*/) {
  auto o = std::make_shared<StudyCliOptions>();
  CLI::App* sub = app.add_subcommand(
      "study", "the pipeline over seeds and ablations: intervals and the paper's claims tested");
  sub->add_option("--seeds", o->seeds, "seeds per axis (dataset seeds, model seeds)")
      ->check(IntegerIn(1, study::kMaxSeeds))
      ->capture_default_str();
  sub->add_option("--ablations", o->ablations,
                  "all, none, or a list of combined,raw,one_hot,arm_only,hand_only,online,no_bias")
      ->capture_default_str();
  sub->add_option("--preset", o->preset, "paper (4,200 trials) or small (CI-sized)")
      ->check(CLI::IsMember({"paper", "small"}))
      ->capture_default_str();
  sub->add_option("--config", o->config, "JSON config file, as for reproduce (base seed: seed)");
  sub->add_option("--out", o->out,
                  "output directory (default results/studies/<preset>-s<seed>-k<K>/); "
                  "finished seeds in it are reused");
  sub->add_option("--threads", o->threads, "threads and generator workers (0 = all cores)")
      ->check(IntegerIn(0, pipeline::limits::kMaxThreads))
      ->capture_default_str();
  // For the resume test: behave as if interrupted after N units.
  sub->add_option("--stop-after", o->stop_after_units, "")
      ->check(IntegerIn(0, 1000000))
      ->group("");
  sub->callback([o] { RunStudyCommand(*o); });
}

}  // namespace nicobench::cli
