// nicobench features --dataset FILE --out DIR [--tau T] [--window W] [--stride S]
//                    [--seed N] [--threads N]
// Stage-1 candidates, |Pearson r| over all frames, Ward linkage, cut at tau, one
// representative per cluster; then windows, stratifies and z-scores the selected arm and
// hand features as the SOM stage will. Writes DIR/features.json and DIR/dendrogram.png.
// Under mpirun each rank reads only its rows of the dataset (bench/pipeline/
// distributed_features.h) and rank 0 writes the same files as one process.
#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

#include "bench/cli/option_checks.h"
#include "bench/cli/subcommand.h"
#include "bench/pipeline/reproduce_config.h"
#include "bench/pipeline/distributed_features.h"
#include "bench/pipeline/feature_stage.h"
#include "core/common/check.h"
#include "core/distributed/communicator.h"
#include "datasets/dataset_io.h"

namespace nicobench::cli {
namespace {

struct FeaturesOptions {
  std::string dataset;
  std::string out;
  double tau = 0.7;
  int window = 30;
  int stride = 15;
  std::optional<std::uint64_t> seed;
  int threads = 0;
};

std::string Join(const std::vector<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : " ") + name;
  return text.empty() ? "(none)" : text;
}

// The candidates, the constant ones, and the selection per set.
void PrintSelection(const pipeline::FeatureAnalysis& analysis, const DatasetHeader& header,
                    const Parallelism& parallelism, const Communicator& world, std::ostream& log) {
  const features::FeatureSelection& s = analysis.selection;
  log << "features: " << analysis.candidate_columns.size() << " candidates over "
      << analysis.correlation.frames << " frames (" << header.trial_count()
      << " trials); correlation " << analysis.correlation_seconds << " s on "
      << parallelism.num_threads() << " threads";
  if (world.distributed()) log << " x " << world.size() << " ranks";
  log << "\n";
  for (std::size_t i = 0; i < analysis.correlation.constant.size(); ++i) {
    if (analysis.correlation.constant[i]) {
      log << "features: note: " << analysis.candidate_names[i]
          << " is constant over all frames (r = 0 to all, never selected)\n";
    }
  }
  const pipeline::FeatureSets sets = pipeline::FeatureSetsOf(analysis);
  std::vector<std::string> context_names;
  for (int c : s.context) context_names.push_back(analysis.candidate_names[c]);
  log << "features: tau " << s.tau << " -> " << s.clusters.size() << " clusters, "
      << s.selected.size() << " selected: " << s.arm.size() << " arm, " << s.hand.size()
      << " hand, " << s.context.size() << " context\n"
      << "  arm:     " << Join(sets.arm_names) << "\n"
      << "  hand:    " << Join(sets.hand_names) << "\n"
      << "  context: " << Join(context_names) << "\n";
}

void RunFeatures(const FeaturesOptions& options) {
  const Parallelism parallelism(options.threads);
  const Communicator& world = Communicator::World();
  const pipeline::HeldDataset dataset = pipeline::HoldDataset(options.dataset, world);
  pipeline::FeatureAnalysis analysis;
  pipeline::CommunicationVolume volume;
  if (world.distributed()) {
    analysis = pipeline::AnalyseFeaturesDistributed(dataset.part, dataset.plan, options.tau,
                                                    parallelism, world, &volume);
  } else {
    analysis = pipeline::AnalyseFeatures(dataset.whole->FrameColumns(), options.tau, parallelism);
  }
  const DatasetHeader& header = dataset.header();
  const std::filesystem::path out_dir(options.out);
  // Only rank 0 prints and writes.
  std::ostringstream discard;
  std::ostream& log = world.is_root() ? std::cout : discard;

  PrintSelection(analysis, header, parallelism, world, log);
  const pipeline::FeatureSets sets = pipeline::FeatureSetsOf(analysis);

  // Windowing summary for the SOM stage; a selection without an arm or hand set, or a
  // dataset too short for one window, still gets its features.json.
  const windowing::WindowParams params{options.window, options.stride};
  const std::uint64_t seed = options.seed.value_or(header.seed);
  std::unique_ptr<pipeline::SomInputs> som_inputs;
  try {
    if (world.distributed()) {
      pipeline::SomInputs parts = pipeline::PrepareSomInputsDistributed(
          dataset.part, dataset.plan, sets, params, seed, parallelism, world, &volume);
      if (!world.is_root()) return;
      som_inputs = std::make_unique<pipeline::SomInputs>(std::move(parts));
    } else {
      som_inputs = std::make_unique<pipeline::SomInputs>(
          pipeline::PrepareSomInputs(*dataset.whole, sets, params, seed, parallelism));
    }
    const Eigen::Index kept = som_inputs->total_windows();
    log << "windowing: W " << params.width << ", S " << params.stride << ": "
              << som_inputs->windows_before_stratification << " windows; stratified to " << kept
              << " ("
              << kept / std::max<Eigen::Index>(
                            1, static_cast<Eigen::Index>(som_inputs->windows_per_action.size()))
              << " per action present), z-scored per arm and hand set\n";
  } catch (const InputError& e) {
    if (!world.is_root()) return;
    log << "windowing: skipped: " << e.what() << "\n";
  }
  if (world.distributed()) {
    log << "mpi: " << volume.bytes << " bytes gathered to and broadcast from rank 0; "
        << volume.seconds << " s in collectives on rank 0 (waiting for the slowest rank included)\n";
  }

  const nlohmann::json doc = pipeline::FeatureAnalysisToJson(
      analysis, options.dataset, header, som_inputs.get(), params, seed);
  pipeline::WriteFeaturesJson(doc, out_dir / "features.json");

  pipeline::DrawFeatureDendrogram(doc, out_dir / "dendrogram.png");
  std::cout << "wrote " << (out_dir / "features.json").string() << ", "
            << (out_dir / "dendrogram.png").string() << "\n";
}

}  // namespace

void AddFeaturesCommand(CLI::App& app, CommandContext& /*context*/) {
  auto options = std::make_shared<FeaturesOptions>();
  CLI::App* sub = app.add_subcommand(
      "features", "correlation, Ward clustering and feature selection on a dataset");
  sub->add_option("--dataset", options->dataset, "HDF5 dataset written by 'nicobench generate'")
      ->required();
  sub->add_option("--out", options->out, "output directory (features.json, dendrogram.png)")
      ->required();
  namespace limits = pipeline::limits;
  sub->add_option("--tau", options->tau, "dendrogram cut height")
      ->check(NumberAbove(0.0, limits::kMaxTau))
      ->capture_default_str();
  sub->add_option("--window", options->window, "window length W in frames")
      ->check(IntegerIn(1, limits::kMaxWindow))
      ->capture_default_str();
  sub->add_option("--stride", options->stride, "window stride S in frames")
      ->check(IntegerIn(1, limits::kMaxWindow))
      ->capture_default_str();
  sub->add_option("--seed", options->seed,
                  "seed of the action stratification (default: the dataset's seed)")
      ->check(IntegerIn(0, limits::kMaxSeed));
  sub->add_option("--threads", options->threads, "threads (0 = all)")
      ->check(IntegerIn(0, limits::kMaxThreads))
      ->capture_default_str();
  sub->callback([options] { RunFeatures(*options); });
}

}  // namespace nicobench::cli
