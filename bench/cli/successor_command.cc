// nicobench successor --dataset FILE --som DIR --out DIR [--grid FILE] [--runs R5,R9]
//                     [--contexts ctx-no,ctx-all] [--horizon 5] [--seed S] [--ablate-state]
//                     [--threads T]
// The successor readout (core/esn/successor_readout.h): next-BMU prediction as a mode
// estimate, scored per horizon beside persistence and the prediction stage's Markov chains
// on the same split and steps. Writes DIR/successor.json (atomically) and prints the h = 1
// figures. Reads the dataset and som.h5 as `esn` and `predict` do.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bench/cli/esn_inputs_loader.h"
#include "bench/cli/field_options.h"
#include "bench/cli/subcommand.h"
#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/esn_stage.h"
#include "bench/pipeline/prediction_stage.h"
#include "bench/pipeline/stopwatch.h"
#include "core/common/build_info.h"
#include "core/common/check.h"
#include "core/common/output_file.h"
#include "core/common/parallelism.h"
#include "core/common/progress.h"
#include "core/esn/successor_readout.h"
#include "datasets/dataset_io.h"

namespace nicobench::cli {
namespace {

struct SuccessorOptions {
  std::string dataset, som_dir, out_dir;
  std::string grid = "bench/configs/esn_grid.json";
  std::vector<std::string> runs = {"R5", "R9"};
  std::vector<std::string> contexts = {"ctx-no", "ctx-all"};
  int horizon = esn::kDefaultHorizon;
  int threads = 0;
  long long seed = -1;  // < 0: the grid file's
  bool ablate_state = false;
};

nlohmann::json HorizonJson(const esn::SuccessorHorizon& h) {
  return {{"h", h.horizon},
          {"samples", h.samples},
          {"arm_top1", h.arm_top1},
          {"hand_top1", h.hand_top1},
          {"markov_arm_top1", h.markov_arm_top1},
          {"markov_hand_top1", h.markov_hand_top1},
          {"persistence_arm_top1", h.persistence_arm_top1},
          {"persistence_hand_top1", h.persistence_hand_top1}};
}

void RunSuccessor(const SuccessorOptions& o) {
  const Parallelism parallelism(o.threads);
  pipeline::EsnGrid grid = pipeline::LoadEsnGrid(o.grid);
  if (o.seed >= 0) pipeline::ReseedEsnGrid(grid, static_cast<std::uint64_t>(o.seed));
  NB_THROW_UNLESS(grid.input.IsDefault(), o.grid << ": expected the default ESN input (both maps' "
                                                    "BMU weight vectors), got another");
  std::vector<const pipeline::EsnRunSpec*> specs;
  for (const std::string& name : o.runs) specs.push_back(&pipeline::FindEsnRun(grid, name));
  std::vector<esn::Context> contexts;
  for (const std::string& c : o.contexts) contexts.push_back(esn::ParseContext(c, "--contexts"));
  const std::filesystem::path som_path = std::filesystem::path(o.som_dir) / "som.h5";
  std::cerr << "successor: reading " << o.dataset << "\n";
  const pipeline::EsnInputs inputs = LoadEsnInputs(ReadDataset(o.dataset), som_path, grid.stride);

  // The ESN stage's split, distance statistics, encoding and Markov chains.
  std::vector<int> actions;
  for (const esn::RawTrialSteps& t : inputs.trials) actions.push_back(t.action);
  const esn::TrialSplit split = esn::StratifiedSplit(actions, grid.train_fraction, grid.seed);
  const esn::InputEncoder encoder(inputs.arm, inputs.hand,
                                  esn::FitDistanceNormaliser(inputs.trials, split.train));
  const pipeline::EncodedTrials encoded =
      pipeline::EncodeTrials(inputs.trials, encoder, parallelism);
  const pipeline::PredictionBaselines baselines = pipeline::BuildPredictionBaselines(
      encoded, split.train, inputs.arm.neurons(), inputs.hand.neurons(), o.horizon);
  esn::LockstepOptions options;
  options.warmup_steps = grid.warmup_steps;
  options.batch_size = grid.batch_size;

  nlohmann::json runs = nlohmann::json::array();
  std::ostringstream summary;  // printed after the progress line
  Progress progress("successor", static_cast<std::int64_t>(specs.size() * contexts.size()), "runs");
  for (const pipeline::EsnRunSpec* spec : specs) {
    const MatrixXf w_res = esn::MakeReservoirMatrix(spec->reservoir).cast<float>();
    for (esn::Context context : contexts) {
      const pipeline::StageClock::time_point start = pipeline::StageClock::now();
      const int dims = encoder.dims(context);
      const esn::Reservoir reservoir(spec->reservoir, w_res,
                                     esn::MakeInputMatrix(spec->reservoir, dims));
      const pipeline::ContextInputs u(encoded, encoder, context);
      auto trials_of = [&](const std::vector<int>& which) {
        std::vector<esn::SuccessorTrial> trials;
        for (int i : which) {
          trials.push_back({u[i], &encoded.trials[i].arm_bmu, &encoded.trials[i].hand_bmu});
        }
        return trials;
      };
      const esn::SuccessorReadout readout = esn::TrainSuccessorReadout(
          reservoir, trials_of(split.train), inputs.arm.neurons(), inputs.hand.neurons(), o.horizon,
          spec->lambda, options, parallelism, !o.ablate_state);
      const double seconds_train = pipeline::SecondsSince(start);
      const std::vector<esn::SuccessorHorizon> scores = esn::EvaluateSuccessorReadout(
          reservoir, readout, trials_of(split.test), baselines.arm_chain, baselines.hand_chain,
          options, parallelism);
      const double seconds = pipeline::SecondsSince(start);
      nlohmann::json horizons = nlohmann::json::array();
      for (const esn::SuccessorHorizon& h : scores) horizons.push_back(HorizonJson(h));
      runs.push_back({{"run", spec->name},
                      {"context", esn::ContextName(context)},
                      {"N", spec->reservoir.units},
                      {"lambda", spec->lambda},
                      {"seconds", seconds},
                      {"seconds_train", seconds_train},
                      {"seconds_test", seconds - seconds_train},
                      {"horizons", horizons}});
      const esn::SuccessorHorizon& h1 = scores.front();
      summary << spec->name << " " << esn::ContextName(context) << " h=1 top-1 A "
              << 100.0 * h1.arm_top1 << " % H " << 100.0 * h1.hand_top1 << " % (Markov A "
              << 100.0 * h1.markov_arm_top1 << " % H " << 100.0 * h1.markov_hand_top1
              << " %, persistence A " << 100.0 * h1.persistence_arm_top1 << " % H "
              << 100.0 * h1.persistence_hand_top1 << " %) " << seconds << " s\n";
      progress.Advance();
    }
  }
  progress.Finish();
  std::cout << summary.str();
  const nlohmann::json document = {{"git_commit", GitCommit()},
                                   {"machine", MachineDescription()},
                                   {"dataset", o.dataset},
                                   {"som", som_path.string()},
                                   {"grid", o.grid},
                                   {"seed", grid.seed},
                                   {"horizon", o.horizon},
                                   {"state_features", !o.ablate_state},
                                   {"threads", parallelism.num_threads()},
                                   {"train_trials", split.train.size()},
                                   {"test_trials", split.test.size()},
                                   {"runs", runs}};
  const std::filesystem::path out_dir(o.out_dir);
  std::filesystem::create_directories(out_dir);
  WriteFileAtomically(out_dir / "successor.json", document.dump(2) + "\n");
  std::cout << "successor: wrote " << (out_dir / "successor.json").string() << "\n";
}

}  // namespace

void AddSuccessorCommand(CLI::App& app, CommandContext& /*context*/) {
  auto options = std::make_shared<SuccessorOptions>();
  CLI::App* sub = app.add_subcommand(
      "successor",
      "next-BMU prediction as a mode estimate (one-hot readout with the current BMU) against "
      "persistence and Markov");
  sub->add_option("--dataset", options->dataset, "dataset HDF5 file (nicobench generate)")
      ->required();
  sub->add_option("--som", options->som_dir, "directory with som.h5 (nicobench som)")->required();
  sub->add_option("--out", options->out_dir, "output directory for successor.json")->required();
  sub->add_option("--grid", options->grid, "ESN grid config (JSON)")->capture_default_str();
  sub->add_option("--runs", options->runs, "runs of the grid")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--contexts", options->contexts, "contexts")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--horizon", options->horizon, "H: steps predicted")
      ->check(CLI::Range(1, 50))
      ->capture_default_str();
  sub->add_option("--seed", options->seed,
                  "split and reservoir seed (< 0: the grid file's; reproduce uses its run seed)")
      ->capture_default_str();
  sub->add_flag("--ablate-state", options->ablate_state,
                "the readout without [x(t); u(t)]: the current BMU's one-hot and the bias only");
  sub->add_option("--threads", options->threads, "OpenMP threads (0 = all)")->capture_default_str();
  sub->callback([options] {
    WithFieldOptions({{"prediction.runs", "--runs"}}, [&] { RunSuccessor(*options); });
  });
}

}  // namespace nicobench::cli
