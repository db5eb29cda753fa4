// nicobench codebook: a map's windows and initial codebook out as text, and a codebook read
// back in and scored with our metrics.
#include <gtest/gtest.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "core/metrics/som_metrics.h"
#include "core/som/som_init.h"
#include "datasets/som_file.h"
#include "tests/bench/cli/run_nicobench.h"
#include "tests/datasets/test_directory.h"

namespace nicobench {
namespace {

using nicobench::test::CommandResult;
using nicobench::test::RunNicobench;

class CodebookCommandTest : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    som::SomConfig config = som::DefaultSomConfig(3, 4);
    config.seed = 5;
    const int n = 40;
    MatrixXf windows(2, n);
    for (int j = 0; j < n; ++j) {
      windows(0, j) = static_cast<float>(j % 7) * 0.3f - 1.0f;
      windows(1, j) = static_cast<float>(j % 5) * 0.4f - 0.8f;
      phase_.push_back(j % 3);
      action_.push_back(j % 7);
      grasp_.push_back(j % 2);
    }
    MatrixXf codebook(2, 12);
    for (int k = 0; k < 12; ++k) codebook.col(k) << 0.1f * k - 0.5f, 0.05f * k * k - 1.0f;
    stored_ = std::make_unique<datasets::StoredSom>(datasets::StoredSom{
        .name = "arm",
        .config = config,
        .map = som::SomMap(config.grid(), codebook),
        .feature_names = {"a", "b"},
        .zscore_mean = VectorXd::Zero(2),
        .zscore_std = VectorXd::Ones(2),
        .windows = windows,
        .window_trial = std::vector<std::int32_t>(n, 0),
        .window_start = std::vector<std::int32_t>(n, 0),
        .window_phase = phase_,
        .window_action = action_,
        .window_grasp = grasp_,
        .history = {}});
    std::filesystem::create_directories(Path("som"));
    datasets::WriteSomFile(Path("som") / "som.h5", {*stored_});
  }
  std::vector<std::int32_t> phase_, action_, grasp_;
  std::unique_ptr<datasets::StoredSom> stored_;
};

// The stored map's own codebook, exported and scored, gives the metrics of the stored map:
// 9 significant digits round-trip every float.
TEST_F(CodebookCommandTest, ScoringTheMapsOwnCodebookGivesItsMetrics) {
  std::ofstream out(Path("own.csv"));
  const MatrixXf& c = stored_->map.codebook();
  char cell[64];
  for (int k = 0; k < c.cols(); ++k) {
    std::snprintf(cell, sizeof cell, "%.9g,%.9g\n", c(0, k), c(1, k));
    out << cell;
  }
  out.close();
  const CommandResult run = RunNicobench("codebook --som " + Path("som").string() +
                                         " --score " + Path("own.csv").string() +
                                         " --export-windows " + Path("w.csv").string() +
                                         " --export-init " + Path("init.csv").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(run.output.substr(run.output.find('{')));
  metrics::SampleLabels labels;
  labels.phase = phase_;
  labels.action = action_;
  labels.grasp = grasp_;
  const metrics::SomReport r =
      metrics::EvaluateSom(stored_->map, stored_->windows, labels, Parallelism(1));
  EXPECT_DOUBLE_EQ(j["quantization_error"].get<double>(), r.quantization_error);
  EXPECT_DOUBLE_EQ(j["topographic_error"].get<double>(), r.topographic_error);
  EXPECT_DOUBLE_EQ(j["phase_purity"].get<double>(), r.phase_purity);
  EXPECT_EQ(j["rows"], 3);
  // The windows and the initial codebook: one sample or neuron a line.
  auto lines = [&](const std::string& name) {
    std::ifstream in(Path(name));
    std::string line;
    int n = 0;
    while (std::getline(in, line)) n += !line.empty();
    return n;
  };
  EXPECT_EQ(lines("w.csv"), 40);
  EXPECT_EQ(lines("init.csv"), 12);
}

TEST_F(CodebookCommandTest, AWrongShapeIsOneClearError) {
  std::ofstream(Path("short.csv")) << "0.1,0.2\n0.3\n";
  const CommandResult run = RunNicobench("codebook --som " + Path("som").string() + " --score " +
                                         Path("short.csv").string());
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.output.find("short.csv: line 2: expected 2 values, got 1"), std::string::npos)
      << run.output;
}

}  // namespace
}  // namespace nicobench
