#include "bench/pipeline/run_report.h"

#include "bench/pipeline/feature_stage.h"
#include "bench/pipeline/som_stage.h"
#include "bench/report/figures_som.h"
#include "bench/report/figures_timeline.h"
#include "bench/report/report_markdown.h"
#include "bench/report/results_document.h"
#include "core/common/check.h"
#include "core/esn/context.h"
#include "datasets/labels.h"
#include "datasets/som_file.h"

namespace nicobench::pipeline {

namespace fs = std::filesystem;

namespace {

MatrixXd MatrixFromRows(const nlohmann::json& rows, int cols) {
  MatrixXd m = MatrixXd::Zero(static_cast<Eigen::Index>(rows.size()), cols);
  for (std::size_t i = 0; i < rows.size(); ++i) {
    NB_THROW_UNLESS(rows[i].size() == static_cast<std::size_t>(cols),
                    "row " << i << ": expected " << cols << " values, got " << rows[i].size());
    for (int j = 0; j < cols; ++j) m(i, j) = rows[i][j].get<double>();
  }
  return m;
}

// A map of som.h5 with its metrics evaluated again on its stored training windows.
TrainedMap MapFromFile(const datasets::StoredSom& stored, const Parallelism& parallelism) {
  metrics::SampleLabels labels;
  labels.phase = stored.window_phase;
  labels.action = stored.window_action;
  labels.grasp = stored.window_grasp;
  return TrainedMap{stored.name, stored.config, som::TrainedSom{stored.map, stored.history},
                    metrics::EvaluateSom(stored.map, stored.windows, labels, parallelism), 0.0};
}

}  // namespace

void DrawSingleTrialFigures(const SingleTrialAnalysis& t, int arm_rows, int arm_cols,
                            const fs::path& figures) {
  if (!t.present || t.truth.empty()) return;
  const std::string trial =
      std::to_string(t.trial_id) + " (" + std::string(ActionNames().at(t.action)) + ")";
  report::BmuTrajectoryFigure trajectory;
  trajectory.rows = arm_rows;
  trajectory.cols = arm_cols;
  for (int k : t.arm_bmu) trajectory.bmu.emplace_back(k / arm_cols, k % arm_cols);
  trajectory.phase = t.truth;
  trajectory.phase_names = PhaseNameList();
  trajectory.title = "A-SOM BMU trajectory of trial " + trial;
  report::DrawBmuTrajectory(trajectory, figures / "bmu_trajectory.png");

  report::PhaseTimelineFigure timeline;
  timeline.ground_truth = t.truth;
  if (!t.ctx_no.empty()) timeline.predictions.push_back({std::string(esn::ContextName(esn::Context::kNone)), t.ctx_no});
  if (!t.ctx_all.empty()) timeline.predictions.push_back({std::string(esn::ContextName(esn::Context::kAll)), t.ctx_all});
  timeline.arm_distribution = t.arm_distribution;
  timeline.hand_distribution = t.hand_distribution;
  timeline.phase_names = PhaseNameList();
  timeline.title = "Phase recognition timeline, trial " + trial;
  report::DrawPhaseTimeline(timeline, figures / "phase_timeline.png");
}

SingleTrialAnalysis SingleTrialFromJson(const nlohmann::json& j) {
  SingleTrialAnalysis t;
  if (j.is_null()) return t;
  try {
    t.present = true;
    t.trial_id = j.at("trial").get<int>();
    t.action = j.at("action").get<int>();
    t.run = j.at("run").get<std::string>();
    t.steps = j.at("steps").get<int>();
    for (auto [key, field] :
         {std::pair{"frame", &t.frame}, std::pair{"truth", &t.truth},
          std::pair{"ctx_no", &t.ctx_no}, std::pair{"ctx_all", &t.ctx_all},
          std::pair{"arm_bmu", &t.arm_bmu}, std::pair{"hand_bmu", &t.hand_bmu}}) {
      *field = j.at(key).get<std::vector<int>>();
    }
    t.ctx_no_accuracy = j.at("ctx_no_accuracy").get<double>();
    t.ctx_all_accuracy = j.at("ctx_all_accuracy").get<double>();
    t.unique_arm_neurons = j.at("unique_neurons").get<int>();
    t.arm_distribution = MatrixFromRows(j.at("arm_distribution"), kPhaseCount);
    t.hand_distribution = MatrixFromRows(j.at("hand_distribution"), kPhaseCount);
  } catch (const nlohmann::json::exception& e) {
    NB_THROW_UNLESS(false, "single_trial: " << e.what());
  }
  return t;
}

void RedrawRun(const fs::path& run_dir, const Parallelism& parallelism) {
  const nlohmann::json results = report::ReadJsonFile(run_dir / "results.json");
  const fs::path figures = run_dir / "figures";
  fs::create_directories(figures);
  const fs::path features_json = run_dir / "features" / "features.json";
  if (fs::exists(features_json)) {
    DrawFeatureDendrogram(report::ReadJsonFile(features_json), figures / "dendrogram.png");
  }
  const fs::path som_h5 = run_dir / "som" / "som.h5";
  int arm_rows = 0, arm_cols = 0;
  if (fs::exists(som_h5)) {
    SomStageResult maps{MapFromFile(datasets::ReadSomFileMap(som_h5, "arm"), parallelism),
                        MapFromFile(datasets::ReadSomFileMap(som_h5, "hand"), parallelism),
                        {},
                        0.0,
                        {}};
    arm_rows = maps.arm.config.rows;
    arm_cols = maps.arm.config.cols;
    DrawSomFigures(maps, figures);
  }
  const fs::path esn_json = run_dir / "esn" / "esn.json";
  if (fs::exists(esn_json) && arm_cols > 0) {
    const nlohmann::json esn = report::ReadJsonFile(esn_json);
    try {
      DrawSingleTrialFigures(SingleTrialFromJson(esn.value("single_trial", nlohmann::json())),
                             arm_rows, arm_cols, figures);
    } catch (const InputError& e) {
      throw InputError(esn_json.string() + ": " + e.what());
    }
  }
  report::RenderResultsFigures(results, figures);
  report::WriteReportMarkdown(results, run_dir);
}

}  // namespace nicobench::pipeline
