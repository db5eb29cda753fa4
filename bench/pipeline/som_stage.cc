#include "bench/pipeline/som_stage.h"

#include <algorithm>

#include "bench/pipeline/stopwatch.h"
#include "bench/report/figures_charts.h"
#include "bench/report/figures_som.h"
#include "core/common/check.h"
#include "core/common/output_file.h"
#include "datasets/labels.h"
#include "datasets/som_file.h"

namespace nicobench::pipeline {

nlohmann::json TrainedMapJson(const TrainedMap& m) {
  const metrics::SomReport& r = m.report;
  nlohmann::json history = nlohmann::json::array();
  for (const som::EpochStats& e : m.trained.history) {
    history.push_back({{"epoch", e.epoch},
                       {"sigma", e.sigma},
                       {"alpha", e.alpha},
                       {"quantization_error", e.quantization_error},
                       {"topographic_error", e.topographic_error}});
  }
  return {{"rows", m.config.rows},
          {"cols", m.config.cols},
          {"algorithm", som::AlgorithmName(m.config.algorithm)},
          {"initialisation", som::InitialisationName(m.config.initialisation)},
          {"epochs", m.config.epochs},
          {"sigma_start", m.config.sigma.start},
          {"sigma_end", m.config.sigma.end},
          {"seed", m.config.seed},
          {"neurons", r.neurons},
          {"active_neurons", r.active_neurons},
          {"active", r.active},
          {"phase_purity", r.phase_purity},
          {"action_purity", r.action_purity},
          {"grasp_purity", r.grasp_purity},
          {"quantization_error", r.quantization_error},
          {"topographic_error", r.topographic_error},
          {"train_seconds", m.train_seconds},
          {"history", history}};
}

namespace {

datasets::StoredSom Stored(const TrainedMap& m, const windowing::Standardizer& standardizer,
                           const std::vector<std::string>& names) {
  return datasets::StoredSom{.name = m.name,
                             .config = m.config,
                             .map = m.trained.map,
                             .feature_names = names,
                             .zscore_mean = standardizer.mean(),
                             .zscore_std = standardizer.stddev(),
                             .windows = MatrixXf(m.trained.map.dimension(), 0),
                             .window_trial = {},
                             .window_start = {},
                             .window_phase = {},
                             .window_action = {},
                             .window_grasp = {},
                             .history = m.trained.history};
}

std::vector<int> ToVector(const VectorXi& v) {
  return std::vector<int>(v.data(), v.data() + v.size());
}
// Purities for the figures: dead neurons (-1) become 0; their label -1 marks them.
std::vector<double> FigurePurity(const VectorXd& v) {
  std::vector<double> out(v.data(), v.data() + v.size());
  for (double& p : out) p = std::max(p, 0.0);
  return out;
}

}  // namespace

metrics::SampleLabels WindowLabels(const windowing::Windows& windows) {
  metrics::SampleLabels labels;
  labels.phase = windows.phase;
  labels.action = windows.action;
  labels.grasp = windows.grasp;
  return labels;
}

TrainedMap TrainSomMap(const std::string& name, ConstRef<MatrixXf> samples, int rows, int cols,
                       const SomStageOptions& options, const metrics::SampleLabels& labels,
                       const Parallelism& parallelism, const SequenceShare* share) {
  som::SomConfig config = som::DefaultSomConfig(rows, cols, options.algorithm);
  config.epochs = options.epochs;
  config.seed = options.seed;
  const auto start = StageClock::now();
  som::TrainedSom trained = som::TrainSom(samples, config, parallelism, share);
  const double seconds = SecondsSince(start);
  const som::BmuResult bmus = som::FindBmus(trained.map, samples, parallelism, true);
  metrics::SomReport report = metrics::EvaluateSom(trained.map, bmus, labels, share);
  return TrainedMap{name, config, std::move(trained), std::move(report), seconds};
}

SomStageResult RunSomStage(const SomInputs& inputs, const SomStageOptions& options,
                           const Parallelism& parallelism) {
  const SequenceShare* share = inputs.share.get();
  NB_THROW_UNLESS(inputs.total_windows() > 0, "som: expected training windows, got none");
  const metrics::SampleLabels labels = WindowLabels(inputs.windows);
  TrainedMap arm = TrainSomMap("arm", inputs.arm, options.arm_rows, options.arm_cols, options,
                               labels, parallelism, share);
  TrainedMap hand = TrainSomMap("hand", inputs.hand, options.hand_rows, options.hand_cols, options,
                                labels, parallelism, share);
  std::vector<som::GridSearchRow> grid_search;
  double grid_search_seconds = 0.0;
  if (!options.arm_grid_search.empty()) {
    const auto start = StageClock::now();
    // The row at the A-SOM's own size is the A-SOM: RunGridSearch would train it with the
    // same configuration (sigma.start reset to the value the A-SOM has, the history off,
    // which changes no weight), so its evaluation is taken instead of training it again.
    const som::SomConfig& a = arm.config;
    const bool arm_size_known = a.sigma.start == std::max(1.0, std::max(a.rows, a.cols) / 2.0);
    std::vector<std::pair<int, int>> to_train;
    for (const auto& size : options.arm_grid_search) {
      if (!arm_size_known || size != std::pair<int, int>(a.rows, a.cols)) to_train.push_back(size);
    }
    const std::vector<som::GridSearchRow> trained =
        to_train.empty() ? std::vector<som::GridSearchRow>()
                         : som::RunGridSearch(inputs.arm, labels, to_train, a, parallelism, share);
    std::size_t next = 0;
    for (const auto& [rows, cols] : options.arm_grid_search) {
      if (arm_size_known && rows == a.rows && cols == a.cols) {
        const metrics::SomReport& r = arm.report;
        grid_search.push_back({rows, cols, r.active, r.phase_purity, r.action_purity,
                               r.grasp_purity, r.quantization_error, r.topographic_error});
      } else {
        grid_search.push_back(trained[next++]);
      }
    }
    grid_search_seconds = SecondsSince(start);
  }
  std::optional<TrainedMap> combined;
  if (options.combined_rows > 0 && options.combined_cols > 0) {
    MatrixXf both(inputs.arm.rows() + inputs.hand.rows(), inputs.arm.cols());
    both << inputs.arm, inputs.hand;
    combined = TrainSomMap("combined", both, options.combined_rows, options.combined_cols, options,
                           labels, parallelism, share);
  }
  return SomStageResult{std::move(arm), std::move(hand), std::move(grid_search),
                        grid_search_seconds, std::move(combined)};
}

nlohmann::json GridSearchRowJson(const som::GridSearchRow& row) {
  return {{"rows", row.rows},
          {"cols", row.cols},
          {"active", row.active},
          {"phase_purity", row.phase_purity},
          {"action_purity", row.action_purity},
          {"grasp_purity", row.grasp_purity},
          {"quantization_error", row.quantization_error},
          {"topographic_error", row.topographic_error}};
}

nlohmann::json SomStageToJson(const SomStageResult& result, const SomStageOptions& options) {
  nlohmann::json search = nlohmann::json::array();
  for (const som::GridSearchRow& row : result.grid_search) search.push_back(GridSearchRowJson(row));
  nlohmann::json out = {{"format", "nicobench.som"},
                        {"format_version", 1},
                        {"seed", options.seed},
                        {"arm", TrainedMapJson(result.arm)},
                        {"hand", TrainedMapJson(result.hand)},
                        {"grid_search", search},
                        {"grid_search_seconds", result.grid_search_seconds}};
  if (result.combined) out["combined"] = TrainedMapJson(*result.combined);
  return out;
}

std::vector<datasets::StoredSom> StoredMapsWithoutWindows(const SomStageResult& result,
                                                          const SomInputs& inputs,
                                                          const FeatureSets& sets) {
  NB_DEMAND(inputs.arm_standardizer.has_value() && inputs.hand_standardizer.has_value());
  return {Stored(result.arm, *inputs.arm_standardizer, sets.arm_names),
          Stored(result.hand, *inputs.hand_standardizer, sets.hand_names)};
}

void WriteSomOutputs(const SomStageResult& result, const SomInputs& inputs, const FeatureSets& sets,
                     const SomStageOptions& options, const nlohmann::json& provenance,
                     const std::filesystem::path& dir) {
  NB_DEMAND(!inputs.share);
  datasets::SomFileWriter writer(dir / "som.h5", StoredMapsWithoutWindows(result, inputs, sets),
                                 inputs.windows.size());
  const windowing::Windows& w = inputs.windows;
  const datasets::SomWindowLabels labels{w.trial, w.start, w.phase, w.action, w.grasp};
  const MatrixXf* const windows[] = {&inputs.arm, &inputs.hand};
  const datasets::SomWindowLabels per_map[] = {labels, labels};
  writer.Append(windows, per_map);
  writer.Commit();
  WriteSomJson(result, inputs, sets, options, provenance, dir);
}

void WriteSomJson(const SomStageResult& result, const SomInputs& inputs, const FeatureSets& sets,
                  const SomStageOptions& options, const nlohmann::json& provenance,
                  const std::filesystem::path& dir) {
  nlohmann::json document = SomStageToJson(result, options);
  document["provenance"] = provenance;
  document["arm"]["features"] = sets.arm_names;
  document["hand"]["features"] = sets.hand_names;
  document["windows"] = inputs.total_windows();
  WriteFileAtomically(dir / "som.json", document.dump(2) + "\n");
}

esn::SomCodebook CodebookOf(const som::SomMap& map, const VectorXd& mean, const VectorXd& stddev) {
  esn::SomCodebook c;
  c.codebook = map.codebook();
  c.mean = mean.cast<float>();
  c.stddev = stddev.cast<float>();
  return c;
}

SomArtifacts SomStage::Run(const FeatureArtifacts& features, const SomStageOptions& config,
                           const Parallelism& parallelism) const {
  const SomInputs& inputs = features.som_inputs;
  NB_DEMAND(inputs.arm_standardizer.has_value() && inputs.hand_standardizer.has_value());
  SomArtifacts out{config, RunSomStage(inputs, config, parallelism), {}, {}, {}};
  out.arm_codebook = CodebookOf(out.maps.arm.trained.map, inputs.arm_standardizer->mean(),
                                inputs.arm_standardizer->stddev());
  out.hand_codebook = CodebookOf(out.maps.hand.trained.map, inputs.hand_standardizer->mean(),
                                 inputs.hand_standardizer->stddev());
  if (out.maps.combined) {
    const auto concat = [](const VectorXd& a, const VectorXd& b) {
      VectorXd v(a.size() + b.size());
      v << a, b;
      return v;
    };
    out.combined_codebook = CodebookOf(
        out.maps.combined->trained.map,
        concat(inputs.arm_standardizer->mean(), inputs.hand_standardizer->mean()),
        concat(inputs.arm_standardizer->stddev(), inputs.hand_standardizer->stddev()));
  }
  return out;
}

void SomArtifacts::Write(const std::filesystem::path& dir, const FeatureArtifacts& features,
                         const nlohmann::json& provenance) const {
  WriteSomOutputs(maps, features.som_inputs, features.sets, config, provenance, dir);
}

void DrawSomFigures(const SomStageResult& result, const std::filesystem::path& figures_dir) {
  const metrics::SomReport& arm = result.arm.report;
  const metrics::SomReport& hand = result.hand.report;

  report::SomLabelMapFigure phase_map;
  phase_map.rows = result.arm.config.rows;
  phase_map.cols = result.arm.config.cols;
  phase_map.labels = ToVector(arm.dominant_phase.label);
  phase_map.purity = FigurePurity(arm.dominant_phase.purity);
  phase_map.label_names = PhaseNameList();
  phase_map.palette = report::PaletteKind::kPhase;
  phase_map.purity_numbers = false;
  phase_map.title = "A-SOM dominant phase per neuron";
  phase_map.mean_purity = arm.phase_purity;
  report::DrawSomLabelMap(phase_map, figures_dir / "a_som_phase.png");

  report::SomLabelMapFigure grasp_map;
  grasp_map.rows = result.hand.config.rows;
  grasp_map.cols = result.hand.config.cols;
  grasp_map.labels = ToVector(hand.dominant_grasp.label);
  grasp_map.purity = FigurePurity(hand.dominant_grasp.purity);
  grasp_map.label_names = GraspNameList();
  grasp_map.palette = report::PaletteKind::kGrasp;
  grasp_map.title = "H-SOM dominant grasp per neuron";
  grasp_map.mean_purity = hand.grasp_purity;
  report::DrawSomLabelMap(grasp_map, figures_dir / "h_som_grasp.png");

  for (const TrainedMap* m : {&result.arm, &result.hand}) {
    report::UMatrixFigure u;
    const int rows = m->config.rows, cols = m->config.cols;
    u.values.resize(rows, cols);
    for (int r = 0; r < rows; ++r) {
      for (int c = 0; c < cols; ++c) u.values(r, c) = m->report.u_matrix(r * cols + c);
    }
    u.title = (m->name == "arm" ? "A-SOM" : "H-SOM") + std::string(" U-matrix");
    report::DrawUMatrix(
        u, figures_dir / (m->name == "arm" ? "a_som_umatrix.png" : "h_som_umatrix.png"));
  }

  report::LineChartFigure training;
  training.title = "SOM training: quantization and topographic error per epoch";
  training.x_label = "epoch";
  training.y_label = "QE (z-score units) / TE (fraction)";
  for (const TrainedMap* m : {&result.arm, &result.hand}) {
    report::LineSeries qe{(m->name == "arm" ? "A-SOM QE" : "H-SOM QE"), {}, {}};
    report::LineSeries te{(m->name == "arm" ? "A-SOM TE" : "H-SOM TE"), {}, {}};
    for (const som::EpochStats& e : m->trained.history) {
      qe.x.push_back(e.epoch + 1);
      qe.y.push_back(e.quantization_error);
      te.x.push_back(e.epoch + 1);
      te.y.push_back(e.topographic_error);
    }
    if (!qe.x.empty()) {
      training.series.push_back(qe);
      training.series.push_back(te);
    }
  }
  if (!training.series.empty()) report::DrawLineChart(training, figures_dir / "som_training.png");
}

}  // namespace nicobench::pipeline
