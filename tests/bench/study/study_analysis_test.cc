#include "bench/study/study_analysis.h"

#include <gtest/gtest.h>

namespace nicobench::study {
namespace {

TEST(StudyAnalysisTest, VerdictRule) {
  EXPECT_EQ(Verdict(true, true, 0.001, 0.02, 5), "holds");
  EXPECT_EQ(Verdict(true, true, -0.02, -0.001, 5), "does not hold");
  EXPECT_EQ(Verdict(true, true, -0.01, 0.0, 5), "does not hold");
  EXPECT_EQ(Verdict(true, true, -0.01, 0.02, 5), "not resolved at 5 seeds");
  EXPECT_EQ(Verdict(true, false, 0.1, 0.1, 1), "not resolved at 1 seeds");
  EXPECT_EQ(Verdict(false, true, -0.004, 0.009, 5), "holds");
  EXPECT_EQ(Verdict(false, true, 0.011, 0.03, 5), "does not hold");
  EXPECT_EQ(Verdict(false, true, -0.03, -0.02, 5), "does not hold");
  EXPECT_EQ(Verdict(false, true, 0.005, 0.02, 5), "not resolved at 5 seeds");
}

UnitResult Unit(std::uint64_t d, std::uint64_t m, double no, double all, double raw,
                double active) {
  UnitResult u;
  u.seeds = {d, m};
  u.metrics["grid/R5/ctx-no"] = no;
  u.metrics["grid/R5/ctx-all"] = all;
  u.metrics["ablation/raw/R5/ctx-no"] = raw;
  u.metrics["ablation/raw/R5/ctx-all"] = raw;
  u.metrics["table1/arm/active"] = active;
  return u;
}

const nlohmann::json* Find(const nlohmann::json& list, const std::string& key,
                           const std::string& value) {
  for (const nlohmann::json& j : list) {
    if (j[key] == value) return &j;
  }
  return nullptr;
}

// Five seeds with a known gain of 1, 2, 3, 4, 5 points: mean 3, sd sqrt(2.5) points and
// the t-interval 3 +- 2.776 sqrt(0.5) points.
TEST(StudyAnalysisTest, ClaimsArePairedOverEachAxis) {
  StudyAxes axes;
  for (int i = 0; i < 5; ++i) {
    axes.data.push_back(Unit(i, 0, 0.90, 0.90 + 0.01 * (i + 1), 0.95, 0.86 + 0.02 * i));
    axes.model.push_back(Unit(0, i, 0.90, 0.90, 0.80, 0.5));
  }
  StudyDescription d;
  d.seeds = 5;
  d.ablations = {Ablation::kRaw};
  d.ablation_run = "R5";
  d.grid_runs = {"R5"};
  const nlohmann::json s = AnalyseStudy(d, axes);
  const nlohmann::json* gain = Find(s["claims"], "id", "context_gain/R5");
  ASSERT_NE(gain, nullptr);
  const nlohmann::json& data = (*gain)["data"];
  EXPECT_NEAR(data["mean"].get<double>(), 0.03, 1e-12);
  EXPECT_NEAR(data["ci95"][0].get<double>(), 0.03 - 0.02776445 * std::sqrt(0.5), 1e-7);
  EXPECT_EQ(data["verdict"], "holds");
  EXPECT_DOUBLE_EQ(data["sign_test_p"].get<double>(), 0.0625);
  EXPECT_DOUBLE_EQ(data["permutation_p"].get<double>(), 0.0625);
  // No spread and no gain on the model axis.
  EXPECT_EQ((*gain)["model"]["verdict"], "does not hold");
  // Raw features beat the SOM on the data axis, lose on the model axis.
  const nlohmann::json* raw = Find(s["claims"], "id", "som_vs_raw/R5/ctx-no");
  ASSERT_NE(raw, nullptr);
  EXPECT_EQ((*raw)["data"]["verdict"], "does not hold");
  EXPECT_EQ((*raw)["model"]["verdict"], "holds");
  // Claims of ablations not run are absent; figures without values are null.
  EXPECT_EQ(Find(s["claims"], "id", "bias/R5/ctx-no"), nullptr);
  const nlohmann::json* active = Find(s["figures"], "key", "table1/arm/active");
  ASSERT_NE(active, nullptr);
  EXPECT_DOUBLE_EQ((*active)["paper"].get<double>(), 0.9);
  EXPECT_TRUE((*active)["data"]["paper_inside"].get<bool>());
  EXPECT_FALSE((*active)["model"]["paper_inside"].get<bool>());
  EXPECT_TRUE(Find(s["figures"], "key", "table1/hand/active")->at("data").is_null());
}

}  // namespace
}  // namespace nicobench::study
