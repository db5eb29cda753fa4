// nicobench som --dataset FILE --features DIR --out DIR [--threads T] [--seed S]
//               [--epochs E] [--online] [--arm RxC] [--hand RxC] [--grid-search RxC,...]
// Windows the features selected in DIR/features.json, trains the A-SOM and the H-SOM and
// writes OUT/som.h5, OUT/som.json and OUT/figures/*.png. Under mpirun each rank reads its
// rows and trains on its part of the windows (bench/pipeline/distributed_som.h), and rank 0
// writes the same files as one process.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "bench/cli/option_checks.h"
#include "bench/cli/subcommand.h"
#include "bench/pipeline/distributed_features.h"
#include "bench/pipeline/distributed_som.h"
#include "bench/pipeline/reproduce_config.h"
#include "bench/pipeline/som_stage.h"
#include "core/common/build_info.h"
#include "core/common/check.h"
#include "core/distributed/communicator.h"
#include "datasets/dataset_io.h"

namespace nicobench::cli {

namespace {

struct SomOptions {
  std::string dataset;
  std::string features;
  std::string out;
  int threads = 0;
  std::optional<std::uint64_t> seed;
  int epochs = 10;
  bool online = false;
  std::vector<int> arm = {35, 35};  // ROWSxCOLS
  std::vector<int> hand = {18, 18};
  std::vector<std::string> grid_search = {"25x25", "30x30", "35x35"};
};

// ROWSxCOLS, each side in the config's range.
std::pair<int, int> GridSize(const std::string& text) {
  return ParseSize(text, "--grid-search", 1, pipeline::limits::kMaxGridSide);
}

// The SOM inputs as one process prepares them: under mpirun each rank reads only its rows
// and keeps its part of the windows, or all of them for the online trainer
// (bench/pipeline/distributed_som.h).
pipeline::SomInputs PrepareInputs(const std::string& path, const pipeline::FeatureSets& sets,
                                  const std::optional<std::uint64_t>& seed, bool online,
                                  const Parallelism& parallelism, const Communicator& world,
                                  std::uint64_t* dataset_seed,
                                  pipeline::CommunicationVolume* volume) {
  if (!world.distributed()) {
    const Dataset dataset = ReadDataset(path);
    *dataset_seed = dataset.header.seed;
    return pipeline::PrepareSomInputs(dataset, sets, windowing::WindowParams{},
                                      seed.value_or(dataset.header.seed), parallelism);
  }
  const pipeline::RankRows plan =
      pipeline::PlanRankRows(ReadDatasetHeader(path), world.rank(), world.size());
  const DatasetRows part = ReadDatasetRows(path, plan.begin, plan.read_end);
  *dataset_seed = part.header.seed;
  return pipeline::PrepareSomInputsDistributed(
      part, plan, sets, windowing::WindowParams{}, seed.value_or(part.header.seed), parallelism,
      world, volume,
      online ? pipeline::SomInputsHeld::kEveryRank : pipeline::SomInputsHeld::kParts);
}

void RunSom(const SomOptions& o) {
  const Parallelism parallelism(o.threads);
  const Communicator& world = Communicator::World();
  const std::filesystem::path features_json = std::filesystem::path(o.features) / "features.json";
  const pipeline::FeatureSets sets = pipeline::ReadFeatureSets(features_json);
  pipeline::CommunicationVolume windows_volume, write_volume;
  std::uint64_t dataset_seed = 0;
  const pipeline::SomInputs inputs = PrepareInputs(o.dataset, sets, o.seed, o.online, parallelism,
                                                   world, &dataset_seed, &windows_volume);

  pipeline::SomStageOptions options;
  options.arm_rows = o.arm[0];
  options.arm_cols = o.arm[1];
  options.hand_rows = o.hand[0];
  options.hand_cols = o.hand[1];
  options.epochs = o.epochs;
  options.algorithm = o.online ? som::Algorithm::kOnline : som::Algorithm::kBatch;
  options.seed = o.seed.value_or(dataset_seed);
  for (const std::string& item : o.grid_search) {
    if (!item.empty()) options.arm_grid_search.push_back(GridSize(item));
  }

  if (world.is_root()) {
    std::cerr << "som: " << inputs.total_windows() << " windows, arm d=" << inputs.arm.rows()
              << ", hand d=" << inputs.hand.rows() << ", " << parallelism.num_threads()
              << " threads";
    if (world.distributed()) std::cerr << " x " << world.size() << " ranks";
    std::cerr << "\n";
  }
  // What each rank holds (the measurement of the split, printed below).
  const std::vector<std::string> held = world.AllGather(std::to_string(inputs.windows.size()));
  const pipeline::SomStageResult result = pipeline::RunSomStage(inputs, options, parallelism);
  const pipeline::CommunicationVolume folds = pipeline::FoldVolumeOf(inputs.share.get());
  const std::filesystem::path out(o.out);
  const nlohmann::json provenance = {{"dataset", o.dataset},
                                     {"features", features_json.string()},
                                     {"git_commit", GitCommit()},
                                     {"threads", parallelism.num_threads()}};
  pipeline::WriteSomOutputsOverRanks(result, inputs, sets, options, provenance, out, world,
                                     &write_volume);
  if (!world.is_root()) return;  // rank 0 wrote and prints
  pipeline::DrawSomFigures(result, out / "figures");

  std::printf("%-5s %-7s %8s %8s %8s %8s %8s %8s %8s\n", "map", "grid", "active", "phase", "action",
              "grasp", "QE", "TE", "seconds");
  for (const pipeline::TrainedMap* m : {&result.arm, &result.hand}) {
    const metrics::SomReport& r = m->report;
    std::printf("%-5s %3dx%-3d %7.1f%% %7.1f%% %7.1f%% %7.1f%% %8.3f %8.3f %8.2f\n",
                m->name.c_str(), m->config.rows, m->config.cols, 100 * r.active,
                100 * r.phase_purity, 100 * r.action_purity, 100 * r.grasp_purity,
                r.quantization_error, r.topographic_error, m->train_seconds);
  }
  if (!result.grid_search.empty()) std::cout << "\n" << som::GridSearchTable(result.grid_search);
  if (world.distributed()) {
    std::cout << "mpi: windows held per rank:";
    for (const std::string& n : held) std::cout << " " << n;
    std::cout << " of " << inputs.total_windows() << "\n";
    std::cout << "mpi: windows " << windows_volume.bytes << " bytes, " << windows_volume.seconds
              << " s; folds " << folds.bytes << " bytes, " << folds.seconds << " s; som.h5 parts "
              << write_volume.bytes << " bytes, " << write_volume.seconds
              << " s in collectives on rank 0 (waiting for the slowest rank included)\n";
  }
  std::cout << "som: wrote " << (out / "som.h5").string() << " and " << (out / "som.json").string()
            << "\n";
}

}  // namespace

void AddSomCommand(CLI::App& app, CommandContext& /*context*/) {
  auto options = std::make_shared<SomOptions>();
  CLI::App* sub = app.add_subcommand("som", "train the arm and hand Self-Organising Maps");
  sub->add_option("--dataset", options->dataset, "dataset HDF5 file (from generate)")->required();
  sub->add_option("--features", options->features, "directory holding features.json")->required();
  sub->add_option("--out", options->out, "output directory for som.h5, som.json, figures/")
      ->required();
  namespace limits = pipeline::limits;
  sub->add_option("--threads", options->threads, "threads (0 = all cores)")
      ->check(IntegerIn(0, limits::kMaxThreads))
      ->capture_default_str();
  sub->add_option("--seed", options->seed, "seed (default: the dataset's seed)")
      ->check(IntegerIn(0, limits::kMaxSeed));
  sub->add_option("--epochs", options->epochs, "training epochs")
      ->check(IntegerIn(1, limits::kMaxEpochs))
      ->capture_default_str();
  sub->add_flag("--online", options->online,
                "online Kohonen training (paper Eq. 1) instead of the parallel batch trainer");
  for (auto [name, grid, help] :
       {std::tuple{"--arm", &options->arm, "A-SOM grid ROWSxCOLS (default 35x35)"},
        std::tuple{"--hand", &options->hand, "H-SOM grid ROWSxCOLS (default 18x18)"}}) {
    sub->add_option(name, *grid, help)->delimiter('x')->expected(2)->check(IntegerIn(1, limits::kMaxGridSide));
  }
  sub->add_option("--grid-search", options->grid_search,
                  "A-SOM sizes ROWSxCOLS to compare, comma-separated ('' = none)")
      ->delimiter(',')
      ->check(CLI::Validator(
          [size = SizeIn(1, limits::kMaxGridSide)](std::string& item) {
            return item.empty() ? std::string() : size(item);  // '' = no grid search
          },
          "ROWSxCOLS"))
      ->capture_default_str();
  sub->callback([options] { RunSom(*options); });
}

}  // namespace nicobench::cli
