// nicobench esn --dataset FILE --som DIR --out DIR [--grid FILE] [--threads T]
// Trains and evaluates the ESN grid (bench/configs/esn_grid.json by default) and writes
// DIR/esn.json and one model file per run and context, DIR/models/<run>_<context>.h5.
#include <filesystem>
#include <iostream>
#include <sstream>

#include "bench/cli/subcommand.h"
#include "bench/pipeline/esn_grid.h"
#include "bench/pipeline/esn_stage.h"
#include "core/common/build_info.h"
#include "core/common/check.h"
#include "core/common/output_file.h"
#include "core/common/parallelism.h"
#include "datasets/dataset_io.h"
#include "datasets/esn_model_file.h"
#include "datasets/schema.h"
#include "datasets/som_file.h"

namespace nicobench::cli {
namespace {

struct EsnOptions {
  std::string dataset;
  std::string som_dir;
  std::string out_dir;
  std::string grid = "bench/configs/esn_grid.json";
  int threads = 0;
  bool models = true;
};

// One map of som.h5 (datasets/som_file.h) as the ESN needs it: codebook and z-score
// statistics.
esn::SomCodebook EsnCodebook(const datasets::StoredSom& stored, const std::string& where) {
  esn::SomCodebook s;
  s.codebook = stored.map.codebook();
  s.mean = stored.zscore_mean.cast<float>();
  s.stddev = stored.zscore_std.cast<float>();
  esn::ValidateSomCodebook(s, where);
  return s;
}

std::string LayoutText(const pipeline::EsnColumnLayout& layout, esn::Context context) {
  std::ostringstream o;
  const std::size_t a = layout.arm_names.size(), h = layout.hand_names.size();
  o << "rows [0," << a << "): A-SOM BMU weight vector (z-scored " << a << " arm features); [" << a
    << "," << a + h << "): H-SOM BMU weight vector";
  std::size_t row = a + h;
  if (esn::UsesAction(context)) {
    o << "; [" << row << "," << row + 7 << "): action one-hot";
    row += 7;
  }
  if (esn::UsesDistance(context)) {
    o << "; " << row++ << ": palm_object_distance z-scored with the training steps' statistics";
  }
  if (esn::UsesContact(context)) o << "; " << row++ << ": object_contact (0/1)";
  return o.str();
}

void Run(const EsnOptions& o) {
  const Parallelism parallelism(o.threads);
  const pipeline::EsnGrid grid = pipeline::LoadEsnGrid(o.grid);
  const std::filesystem::path som_path = std::filesystem::path(o.som_dir) / "som.h5";
  pipeline::EsnColumnLayout layout;
  const datasets::StoredSom arm_map = datasets::ReadSomFileMap(som_path, "arm");
  const datasets::StoredSom hand_map = datasets::ReadSomFileMap(som_path, "hand");
  const esn::SomCodebook arm = EsnCodebook(arm_map, som_path.string() + ": /arm");
  const esn::SomCodebook hand = EsnCodebook(hand_map, som_path.string() + ": /hand");
  layout.arm_names = arm_map.feature_names;
  layout.hand_names = hand_map.feature_names;
  for (const std::string& name : layout.arm_names) layout.arm.push_back(ColumnIndex(name));
  for (const std::string& name : layout.hand_names) layout.hand.push_back(ColumnIndex(name));
  layout.distance = ColumnIndex("palm_object_distance");
  layout.contact = ColumnIndex("object_contact");

  std::cerr << "esn: reading " << o.dataset << "\n";
  const Dataset dataset = ReadDataset(o.dataset);
  const std::vector<esn::RawTrialSteps> trials =
      pipeline::ExtractDatasetTrialSteps(dataset, layout, grid.stride);
  std::cerr << "esn: " << trials.size() << " trials, " << grid.runs.size() * grid.contexts.size()
            << " runs on " << parallelism.num_threads() << " threads\n";
  const pipeline::EsnStageResult result =
      pipeline::RunEsnStage(trials, arm, hand, grid, parallelism);

  const std::filesystem::path out_dir(o.out_dir);
  nlohmann::json j = pipeline::EsnStageToJson(result, grid, layout, parallelism.num_threads());
  j["git_commit"] = GitCommit();
  j["machine"] = MachineDescription();
  j["dataset"] = o.dataset;
  j["som"] = som_path.string();
  if (o.models) {
    for (std::size_t k = 0; k < result.runs.size(); ++k) {
      const pipeline::EsnRunResult& run = result.runs[k];
      const std::string name = run.run + "_" + std::string(esn::ContextName(run.context)) + ".h5";
      datasets::EsnModel m;
      m.run = run.run;
      m.context = run.context;
      m.reservoir = run.reservoir;
      m.lambda = run.lambda;
      m.bias = grid.readout_bias;
      m.stride = grid.stride;
      m.warmup_steps = grid.warmup_steps;
      m.distance = result.distance;
      m.arm_features = layout.arm_names;
      m.hand_features = layout.hand_names;
      m.input_layout = LayoutText(layout, run.context);
      m.w_res = run.w_res;
      m.w_in = run.w_in;
      m.w_out = run.w_out;
      m.test = run.test_predictions;
      datasets::WriteEsnModel(out_dir / "models" / name, m);
      j["runs"][k]["model_file"] = "models/" + name;
    }
  }
  WriteFileAtomically(out_dir / "esn.json", j.dump(2) + "\n");
  for (const pipeline::EsnRunResult& run : result.runs) {
    std::cout << run.run << " " << esn::ContextName(run.context) << " N=" << run.reservoir.units
              << " PRA " << 100.0 * run.evaluation.pra << " % (" << run.seconds << " s)\n";
  }
  std::cout << "esn: wrote " << (out_dir / "esn.json").string() << " in " << result.seconds_total
            << " s\n";
}

}  // namespace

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
  sub->add_option("--threads", options->threads, "OpenMP threads (0 = all)")->capture_default_str();
  sub->add_flag("!--no-models", options->models, "do not write the per-run model files");
  sub->callback([options] { Run(*options); });
}

}  // namespace nicobench::cli
