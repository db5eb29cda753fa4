#include "bench/pipeline/feature_stage.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/common/check.h"
#include "core/common/random.h"
#include "datasets/schema.h"

namespace nicobench::pipeline {
namespace {

std::string ReadJsonText(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// A synthetic in-memory dataset whose candidates are noisy copies of six independent
// latent signals: arm candidates 0-9 of A1, the other arm candidates of A2; hand
// candidates split in three groups (H1, H2, H3) by position; all context candidates of C.
// Within a group |r| ~ 0.999, across groups ~ 0, so the cut at 0.7 must give exactly six
// clusters: 2 arm, 3 hand, 1 context. object_contact is constant (0) when requested.
Dataset MakeDataset(int trials, bool constant_contact) {
  Dataset data;
  std::int64_t total = 0;
  for (int t = 0; t < trials; ++t) {
    TrialRecord trial;
    trial.index = t;
    trial.action = t % 7 == 6 && t % 2 == 0 ? 0 : t % 7;  // action 6 is the rarest
    trial.grasp = t % 6;
    trial.start = total;
    trial.length = 60 + (t * 17) % 50;
    total += trial.length;
    data.header.trials.push_back(trial);
  }
  data.header.frame_count = total;
  data.header.seed = 3;
  data.frames.resize(total, kColumnCount);
  data.phases.resize(total);
  const std::vector<int> candidates = Stage1Candidates();
  int arm_seen = 0, hand_seen = 0;
  std::vector<int> latent_of(kColumnCount, -1);
  for (int c : candidates) {
    const FeatureSide side = SideOf(Columns()[c].group);
    if (side == FeatureSide::kArm) latent_of[c] = arm_seen++ < 10 ? 0 : 1;
    if (side == FeatureSide::kHand) latent_of[c] = 2 + (hand_seen++ % 3);
    if (side == FeatureSide::kContext) latent_of[c] = 5;
  }
  Rng rng(1, 0);
  for (std::int64_t f = 0; f < total; ++f) {
    double latent[6];
    for (double& l : latent) l = rng.Normal();
    for (int c = 0; c < kColumnCount; ++c) {
      const double value = latent_of[c] >= 0
                               ? (1.0 + 0.1 * c) * latent[latent_of[c]] + 0.05 * rng.Normal()
                               : rng.Normal();
      data.frames(f, c) = static_cast<float>(value);
    }
    if (constant_contact) data.frames(f, col::kObjectContact) = 0.0f;
    data.phases(f) = static_cast<int>(f % 27);
  }
  return data;
}

TEST(FeatureStageTest, FindsTheLatentGroups) {
  const Dataset data = MakeDataset(60, false);
  const FeatureAnalysis a = AnalyseFeatures(data.FrameColumns(), 0.7, Parallelism(2));
  EXPECT_EQ(a.candidate_columns.size(), 57u);
  EXPECT_EQ(a.linkage.z.rows(), 56);
  EXPECT_EQ(a.selection.clusters.size(), 6u);
  EXPECT_EQ(a.selection.arm.size(), 2u);
  EXPECT_EQ(a.selection.hand.size(), 3u);
  EXPECT_EQ(a.selection.context.size(), 1u);
  // Each selected feature comes from a different latent group, on the right side.
  for (int column : a.ArmColumns()) EXPECT_EQ(SideOf(Columns()[column].group), FeatureSide::kArm);
  for (int column : a.HandColumns()) {
    EXPECT_EQ(SideOf(Columns()[column].group), FeatureSide::kHand);
  }
  // 1 and 2 threads give the same analysis.
  const FeatureAnalysis serial = AnalyseFeatures(data.FrameColumns(), 0.7, Parallelism(1));
  EXPECT_EQ(serial.correlation.r, a.correlation.r);
  EXPECT_EQ(serial.linkage.z, a.linkage.z);
  EXPECT_EQ(serial.selection.selected, a.selection.selected);
}

TEST(FeatureStageTest, ConstantCandidateIsReportedNotSelected) {
  const Dataset data = MakeDataset(30, true);
  const FeatureAnalysis a = AnalyseFeatures(data.FrameColumns(), 0.7, Parallelism(2));
  const auto it =
      std::find(a.candidate_columns.begin(), a.candidate_columns.end(), col::kObjectContact);
  ASSERT_NE(it, a.candidate_columns.end());
  const auto index = static_cast<std::size_t>(it - a.candidate_columns.begin());
  EXPECT_TRUE(a.correlation.constant[index]);
  EXPECT_TRUE(a.correlation.r.allFinite());
  EXPECT_EQ(
      std::count(a.selection.selected.begin(), a.selection.selected.end(), static_cast<int>(index)),
      0);
}

TEST(FeatureStageTest, JsonRoundTripAndSomInputs) {
  const Dataset data = MakeDataset(70, false);
  const windowing::WindowParams params{30, 15};
  const FeatureArtifacts artifacts =
      FeatureStage().Run(data, FeatureStageConfig{0.7, params, 11}, Parallelism(2));
  const FeatureAnalysis& a = artifacts.analysis;
  const FeatureSets& sets = artifacts.sets;
  for (std::size_t i = 0; i < sets.arm_columns.size(); ++i) {
    EXPECT_EQ(sets.arm_names[i], Columns()[sets.arm_columns[i]].name);
  }
  const SomInputs& inputs = artifacts.som_inputs;
  // Stratified: every action keeps the smallest action's count.
  std::map<int, int> per_action;
  for (std::int32_t action : inputs.windows.action) ++per_action[action];
  ASSERT_EQ(per_action.size(), 7u);
  const std::int64_t smallest =
      *std::min_element(inputs.windows_per_action.begin(), inputs.windows_per_action.end());
  for (const auto& [action, count] : per_action) EXPECT_EQ(count, smallest) << action;
  // Z-scored per set: mean 0, population variance 1.
  ASSERT_EQ(inputs.arm.rows(), 2);
  ASSERT_EQ(inputs.hand.rows(), 3);
  for (const MatrixXf* m : {&inputs.arm, &inputs.hand}) {
    for (Eigen::Index i = 0; i < m->rows(); ++i) {
      const Eigen::RowVectorXd row = m->row(i).cast<double>();
      EXPECT_NEAR(row.mean(), 0.0, 1e-5);
      EXPECT_NEAR((row.array() - row.mean()).square().mean(), 1.0, 1e-4);
    }
  }

  const nlohmann::json doc =
      FeatureAnalysisToJson(a, "synthetic.h5", data.header, &inputs, params, 11);
  EXPECT_EQ(doc["R"].size(), 57u);
  EXPECT_EQ(doc["R"][0].size(), 57u);
  EXPECT_EQ(doc["Z"].size(), 56u);
  EXPECT_EQ(doc["Z"][0].size(), 4u);
  EXPECT_EQ(doc["counts"]["selected"], 6);
  EXPECT_EQ(doc["windowing"]["stratified_windows"], inputs.windows.size());

  const std::filesystem::path dir = std::filesystem::temp_directory_path() /
                                    ("nicobench_feature_stage_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  artifacts.Write(dir, "synthetic.h5", data.header);
  EXPECT_EQ(ReadJsonText(dir / "features.json"), doc.dump(1) + "\n");
  const FeatureSets back = ReadFeatureSets(dir / "features.json");
  EXPECT_EQ(back.arm_columns, sets.arm_columns);
  EXPECT_EQ(back.hand_columns, sets.hand_columns);
  EXPECT_EQ(back.arm_names, sets.arm_names);
  EXPECT_EQ(back.tau, 0.7);
  std::filesystem::remove_all(dir);
}

TEST(FeatureStageTest, BadFeaturesJsonNamesFileAndKey) {
  const auto expect_error = [](const std::string& text, const std::string& fragment) {
    try {
      ParseFeatureSets(text, "f.json");
      ADD_FAILURE() << "expected InputError for " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const std::string good_selected =
      R"("selected": {"arm": ["dq_r_elbow_y"], "arm_columns": [15],
                      "hand": ["aperture_rate"], "hand_columns": [91]})";
  const FeatureSets ok = ParseFeatureSets(
      R"({"format": "nicobench.features", "version": 1, "tau": 0.7, )" + good_selected + "}",
      "f.json");
  EXPECT_EQ(ok.arm_columns, (std::vector<int>{ColumnIndex("dq_r_elbow_y")}));
  expect_error(R"({"format": "other", "version": 1})", "f.json: format");
  expect_error(R"({"format": "nicobench.features", "version": 2, "tau": 0.7})", "f.json: version");
  expect_error(R"({"format": "nicobench.features", "version": 1, "tau": 0.7, "selected":
      {"arm": ["dq_r_elbow_y"], "arm_columns": [16], "hand": ["aperture_rate"],
       "hand_columns": [91]}})",
               "f.json: selected.arm_columns[0]");
  expect_error(R"({"format": "nicobench.features", "version": 1, "tau": 0.7, "selected":
      {"arm": ["q_r_elbow_y"], "arm_columns": [9], "hand": ["aperture_rate"],
       "hand_columns": [91]}})",
               "excluded by Stage 1");
  expect_error(R"({"format": "nicobench.features", "version": 1, "tau": 0.7, "selected":
      {"arm": ["dq_r_elbow_y"], "arm_columns": [15]}})",
               "f.json: selected.hand: missing");
  EXPECT_THROW(ReadFeatureSets("/nonexistent/features.json"), InputError);
}

TEST(FeatureStageTest, RejectsWrongFrameShape) {
  EXPECT_THROW(AnalyseFeatures(MatrixXf::Zero(57, 10), 0.7, Parallelism(1)), InputError);
}

}  // namespace
}  // namespace nicobench::pipeline
