// nicobench esn --dataset FILE --som DIR --out DIR [--grid FILE] [--seed S] [--threads T]
//               [--teams N]
// Trains and evaluates the ESN grid (bench/configs/esn_grid.json by default) and writes
// DIR/esn.json and one model file per run and context, DIR/models/<run>_<context>.h5.
// Under mpirun each rank reads its rows (the trial steps are then gathered to all), the
// runs are divided over N teams of ranks, each run split over its team's ranks by lockstep
// groups (bench/pipeline/distributed_esn_grid.h; N = 0: the team count and sizes of least
// predicted time, bench/pipeline/esn_team_plan.h; N = 1: every run over all ranks); rank 0
// writes the files of one process.
//
// nicobench predict --dataset FILE --som DIR --out DIR [--grid FILE] [--runs R1,R5,R8,R9]
//                   [--contexts ctx-no,ctx-all] [--horizon 5] [--seed S] [--threads T]
// Next-primitive prediction on the same inputs (bench/pipeline/prediction_stage.h):
// DIR/prediction.json. Both commands read the dataset and som.h5 the same way.
#include <filesystem>
#include <iostream>

#include "bench/cli/esn_inputs_loader.h"
#include "bench/cli/subcommand.h"
#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/esn_stage.h"
#include "bench/pipeline/prediction_stage.h"
#include "core/common/build_info.h"
#include "core/common/check.h"
#include "core/common/parallelism.h"
#include "core/distributed/communicator.h"
#include "datasets/dataset_io.h"
#include "datasets/schema.h"
#include "datasets/som_file.h"

namespace nicobench::cli {
namespace {

struct EsnOptions {
  std::string dataset;
  std::string som_dir;
  std::string out_dir;
  std::string grid = "bench/configs/esn_grid.json";
  long long seed = -1;  // < 0: the grid file's
  int threads = 0;
  int teams = 0;
  bool models = true;
};

void Run(const EsnOptions& o) {
  const Parallelism parallelism(o.threads);
  const Communicator& world = Communicator::World();
  pipeline::EsnGrid grid = pipeline::LoadEsnGrid(o.grid);
  if (o.seed >= 0) pipeline::ReseedEsnGrid(grid, static_cast<std::uint64_t>(o.seed));
  const std::filesystem::path som_path = std::filesystem::path(o.som_dir) / "som.h5";
  if (world.is_root()) std::cerr << "esn: reading " << o.dataset << "\n";
  pipeline::CommunicationVolume inputs_volume;
  const pipeline::EsnInputs inputs =
      LoadEsnInputs(o.dataset, som_path, grid.stride, parallelism, world, &inputs_volume);
  if (world.is_root()) {
    std::cerr << "esn: " << inputs.trials.size() << " trials, "
              << grid.runs.size() * grid.contexts.size() << " runs on " << parallelism.num_threads()
              << " threads";
    if (world.distributed()) std::cerr << " x " << world.size() << " ranks";
    std::cerr << "\n";
  }
  const pipeline::EsnArtifacts esn =
      pipeline::EsnStage().Run(inputs, grid, parallelism, /*show_progress=*/world.is_root(), &world,
                               /*prediction=*/nullptr, o.teams);
  if (!world.is_root()) return;  // rank 0 writes and prints
  const std::filesystem::path out_dir(o.out_dir);
  esn.Write(out_dir,
            {{"git_commit", GitCommit()},
             {"machine", MachineDescription()},
             {"dataset", o.dataset},
             {"som", som_path.string()}},
            o.models);
  for (const pipeline::EsnRunResult& run : esn.result.runs) {
    std::cout << run.run << " " << esn::ContextName(run.context) << " N=" << run.reservoir.units
              << " PRA " << 100.0 * run.evaluation.pra << " % (" << run.seconds << " s)\n";
  }
  if (world.distributed()) {
    std::cout << "mpi: " << pipeline::DescribeEsnTeamPlan(*esn.result.plan) << "; trial steps "
              << inputs_volume.bytes << " bytes, " << inputs_volume.seconds << " s; encoded steps "
              << esn.result.encode_communication_bytes << " bytes, "
              << esn.result.encode_communication_seconds << " s; runs "
              << esn.result.communication_bytes << " bytes, " << esn.result.communication_seconds
              << " s in collectives on rank 0 (waiting for the slowest rank included)\n";
  }
  std::cout << "esn: wrote " << (out_dir / "esn.json").string() << " in "
            << esn.result.seconds_total << " s\n";
}

struct PredictOptions {
  std::string dataset, som_dir, out_dir;
  std::string grid = "bench/configs/esn_grid.json";
  std::vector<std::string> runs = {"R1", "R5", "R8", "R9"};
  std::vector<std::string> contexts = {"ctx-no", "ctx-all"};
  int horizon = esn::kDefaultHorizon;
  double lambda = -1.0;
  bool readout_input = true;
  int prefix = 10;
  long long seed = -1;  // < 0: the grid file's
  int threads = 0;
};

void RunPredict(const PredictOptions& o) {
  const Parallelism parallelism(o.threads);
  pipeline::EsnGrid grid = pipeline::LoadEsnGrid(o.grid);
  if (o.seed >= 0) pipeline::ReseedEsnGrid(grid, static_cast<std::uint64_t>(o.seed));
  pipeline::PredictionOptions options;
  options.runs = o.runs;
  options.contexts.clear();
  for (const std::string& c : o.contexts)
    options.contexts.push_back(esn::ParseContext(c, "--contexts"));
  options.horizon = o.horizon;
  options.lambda = o.lambda;
  options.readout_input = o.readout_input;
  options.imagine_prefix = o.prefix;
  const std::filesystem::path som_path = std::filesystem::path(o.som_dir) / "som.h5";
  esn::MapWidths widths;
  std::cerr << "predict: reading " << o.dataset << "\n";
  const pipeline::EsnInputs inputs =
      LoadEsnInputs(ReadDataset(o.dataset), som_path, grid.stride, &widths);
  const pipeline::PredictionArtifacts p =
      pipeline::PredictionStage().Run(inputs, grid, options, widths, parallelism);
  p.Write(o.out_dir, {{"git_commit", GitCommit()},
                      {"machine", MachineDescription()},
                      {"dataset", o.dataset},
                      {"som", som_path.string()},
                      {"grid", o.grid},
                      {"threads", parallelism.num_threads()}});
  for (const pipeline::PredictionRunResult& run : p.result.runs) {
    const esn::HorizonMetrics& m = run.evaluation.model[0];
    std::cout << run.run << " " << esn::ContextName(run.context) << " h=1 top-1 A " << m.arm_top1
              << " H " << m.hand_top1 << " (persistence A "
              << run.evaluation.persistence[0].arm_top1 << ", Markov A "
              << run.evaluation.markov[0].arm_top1 << ") " << run.seconds << " s\n";
  }
  std::cout << "predict: wrote " << (std::filesystem::path(o.out_dir) / "prediction.json").string()
            << " in " << p.result.seconds_total << " s\n";
}

}  // namespace

void AddPredictCommand(CLI::App& app, CommandContext& /*context*/) {
  auto options = std::make_shared<PredictOptions>();
  CLI::App* sub = app.add_subcommand(
      "predict", "next-primitive prediction: ESN readouts of the BMU vectors at t+1..t+H");
  sub->add_option("--dataset", options->dataset, "dataset HDF5 file (nicobench generate)")
      ->required();
  sub->add_option("--som", options->som_dir, "directory with som.h5 (nicobench som)")->required();
  sub->add_option("--out", options->out_dir, "output directory for prediction.json")->required();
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
  sub->add_option("--lambda", options->lambda,
                  "ridge lambda of the prediction readout (< 0: the run's)")
      ->capture_default_str();
  sub->add_option("--prefix", options->prefix,
                  "imagination: observed steps after the warm-up (0: no imagination)")
      ->check(CLI::Range(0, 10000))
      ->capture_default_str();
  sub->add_flag("!--no-readout-input", options->readout_input,
                "prediction readout on x(t) only (default: [x(t); u(t)])");
  sub->add_option("--seed", options->seed,
                  "split and reservoir seed (< 0: the grid file's; reproduce uses its run seed)")
      ->capture_default_str();
  sub->add_option("--threads", options->threads, "OpenMP threads (0 = all)")->capture_default_str();
  sub->callback([options] { RunPredict(*options); });
}

void AddEsnCommand(CLI::App& app, CommandContext& /*context*/) {
  auto options = std::make_shared<EsnOptions>();
  CLI::App* sub =
      app.add_subcommand("esn", "train and evaluate the Echo State Network phase recognisers");
  sub->add_option("--dataset", options->dataset, "dataset HDF5 file (nicobench generate)")
      ->required();
  sub->add_option("--som", options->som_dir, "directory with som.h5 (nicobench som)")->required();
  sub->add_option("--out", options->out_dir, "output directory for esn.json and models/")
      ->required();
  sub->add_option("--grid", options->grid, "ESN grid config (JSON)")->capture_default_str();
  sub->add_option("--seed", options->seed,
                  "split and reservoir seed (< 0: the grid file's; reproduce uses its run seed)")
      ->capture_default_str();
  sub->add_option("--threads", options->threads, "OpenMP threads (0 = all)")->capture_default_str();
  sub->add_option("--teams", options->teams,
                  "under mpirun: teams of ranks the runs are divided over (0: planned from the "
                  "runs' predicted costs; 1: every run split over all ranks)")
      ->capture_default_str();
  sub->add_flag("!--no-models", options->models, "do not write the per-run model files");
  sub->callback([options] { Run(*options); });
}

}  // namespace nicobench::cli
