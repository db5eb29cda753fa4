#include "bench/report/compare.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "bench/report/json_path.h"
#include "bench/report/results_document.h"
#include "core/common/check.h"

namespace nicobench::report {
namespace {

nlohmann::json Results() { return ReadJsonFile("tests/testdata/results_full.json"); }

// A baseline recorded from the fixture itself with the default metric list.
Baseline SelfBaseline() {
  const Baseline empty =
      ParseBaseline(MakeBaselineTemplate(DefaultBaselinePaths(), "self"), "template");
  return ParseBaseline(UpdateBaseline(empty, Results(), "results_full.json"), "self");
}

const MetricComparison& Row(const Comparison& comparison, const std::string& path) {
  for (const MetricComparison& m : comparison.metrics) {
    if (m.path == path) return m;
  }
  ADD_FAILURE() << path << " not compared";
  static const MetricComparison none;
  return none;
}

constexpr const char* kPra = "esn.runs[run=R5,context=ctx-no].pra";

TEST(CompareTest, IdenticalResultsPass) {
  const Comparison comparison = CompareResults(SelfBaseline(), Results());
  EXPECT_FALSE(comparison.Failed()) << FormatComparison(comparison);
  EXPECT_EQ(comparison.Count(Verdict::kOk), static_cast<int>(DefaultBaselinePaths().size()));
  EXPECT_NE(FormatComparison(comparison).find("PASS"), std::string::npos);
}

TEST(CompareTest, OnePointPraDropFails) {
  nlohmann::json results = Results();
  for (auto& run : results["esn"]["runs"]) {
    if (run["run"] == "R5" && run["context"] == "ctx-no")
      run["pra"] = run["pra"].get<double>() - 0.01;
  }
  const Comparison comparison = CompareResults(SelfBaseline(), results);
  EXPECT_TRUE(comparison.Failed());
  EXPECT_EQ(Row(comparison, kPra).verdict, Verdict::kRegressed);
  EXPECT_NEAR(Row(comparison, kPra).difference, -0.01, 1e-12);
  EXPECT_EQ(comparison.Count(Verdict::kRegressed), 1);
  const std::string table = FormatComparison(comparison);
  EXPECT_NE(table.find("REGRESSED"), std::string::npos);
  EXPECT_NE(table.find("FAIL"), std::string::npos);
}

TEST(CompareTest, ImprovementPasses) {
  nlohmann::json results = Results();
  results["som"]["hand"]["grasp_purity"] = 0.99;      // higher is better
  results["som"]["arm"]["quantization_error"] = 0.5;  // lower is better
  const Comparison comparison = CompareResults(SelfBaseline(), results);
  EXPECT_FALSE(comparison.Failed()) << FormatComparison(comparison);
  EXPECT_EQ(Row(comparison, "som.hand.grasp_purity").verdict, Verdict::kImproved);
  EXPECT_EQ(Row(comparison, "som.arm.quantization_error").verdict, Verdict::kImproved);
}

TEST(CompareTest, MissingMetricFails) {
  nlohmann::json results = Results();
  results.erase("single_trial");
  const Comparison comparison = CompareResults(SelfBaseline(), results);
  EXPECT_TRUE(comparison.Failed());
  EXPECT_EQ(Row(comparison, "single_trial.ctx_no_accuracy").verdict, Verdict::kMissing);
}

TEST(CompareTest, ChangedCountsAndNamesFail) {
  nlohmann::json results = Results();
  results["features"]["selected"] = 21;
  results["features"]["selected_names"][0] = "something_else";
  const Comparison comparison = CompareResults(SelfBaseline(), results);
  EXPECT_EQ(Row(comparison, "features.selected").verdict, Verdict::kRegressed);
  EXPECT_EQ(Row(comparison, "features.selected_names").verdict, Verdict::kRegressed);
}

// A run compared with another tracks both decoders of the prediction readout and both
// closed loops of the imagination for R5 and R9: a support decoder's top-1 half a point
// lower, a grid distance 0.05 cells longer or an imagination 0.1 steps shorter fails.
TEST(CompareTest, MovedPredictionAndImaginationFiguresFail) {
  const nlohmann::json reference = Results();
  const Baseline baseline = BaselineFromResults(reference, "results_full.json");
  const std::string support_top1 =
      "prediction.runs[run=R9,context=ctx-all].horizons[h=1,method=model_support].arm_top1";
  const std::string grid =
      "prediction.runs[run=R5,context=ctx-no].horizons[h=3,method=model].arm_grid_distance";
  const std::string steps =
      "prediction.runs[run=R5,context=ctx-all].imagination.esn_support_steps_until_wrong";
  const std::string order =
      "prediction.runs[run=R9,context=ctx-no].imagination.esn_in_order_fraction";
  for (const std::string& path : {support_top1, grid, steps, order}) {
    EXPECT_NE(std::find_if(baseline.metrics.begin(), baseline.metrics.end(),
                           [&](const BaselineMetric& m) { return m.path == path; }),
              baseline.metrics.end())
        << path;
  }
  EXPECT_FALSE(CompareResults(baseline, reference).Failed());
  const std::vector<std::pair<std::string, double>> moves = {
      {support_top1, -0.0051}, {grid, +0.05}, {steps, -0.1}, {order, -0.01}};
  for (const auto& [path, move] : moves) {
    nlohmann::json results = reference;
    auto* value = const_cast<nlohmann::json*>(FindJsonPath(results, path));
    ASSERT_NE(value, nullptr) << path;
    *value = value->get<double>() + move;
    const Comparison comparison = CompareResults(baseline, results);
    EXPECT_TRUE(comparison.Failed()) << path;
    EXPECT_EQ(Row(comparison, path).verdict, Verdict::kRegressed) << path;
    EXPECT_EQ(comparison.Count(Verdict::kRegressed), 1) << path;
    // Within the tolerance, or the other way, passes.
    *value = value->get<double>() - move + move / 4;
    EXPECT_FALSE(CompareResults(baseline, results).Failed()) << path;
    *value = value->get<double>() - move / 4 - move;
    EXPECT_EQ(Row(CompareResults(baseline, results), path).verdict, Verdict::kImproved) << path;
  }
}

// Dyadic numbers so every sum and product below is exact in binary floating point.
Baseline OneMetric(const char* extra) {
  return ParseBaseline(
      nlohmann::json::parse(std::string(R"({"metrics": [{"path": "x", "value": 0.5)") + extra +
                            "}]}"),
      "inline");
}

TEST(CompareTest, ToleranceArithmeticIsExact) {
  EXPECT_EQ((Tolerance{0.25, 0.0}).For(8.0), 0.25);
  EXPECT_EQ((Tolerance{0.25, 0.125}).For(8.0), 1.0);   // relative x baseline wins
  EXPECT_EQ((Tolerance{0.25, 0.125}).For(-8.0), 1.0);  // on |baseline|
  EXPECT_EQ((Tolerance{0.25, 0.125}).For(1.0), 0.25);  // absolute wins

  const Baseline higher = OneMetric(R"(, "direction": "higher", "absolute": 0.125)");
  EXPECT_EQ(CompareResults(higher, {{"x", 0.375}}).metrics[0].verdict,
            Verdict::kOk);  // drop == tolerance
  EXPECT_EQ(CompareResults(higher, {{"x", 0.3749999}}).metrics[0].verdict, Verdict::kRegressed);
  EXPECT_EQ(CompareResults(higher, {{"x", 0.625}}).metrics[0].verdict, Verdict::kOk);
  EXPECT_EQ(CompareResults(higher, {{"x", 0.6250001}}).metrics[0].verdict, Verdict::kImproved);
  EXPECT_EQ(CompareResults(higher, {{"x", 0.375}}).metrics[0].tolerance, 0.125);

  const Baseline lower = OneMetric(R"(, "direction": "lower", "relative": 0.5)");  // tol 0.25
  EXPECT_EQ(CompareResults(lower, {{"x", 0.75}}).metrics[0].verdict, Verdict::kOk);
  EXPECT_EQ(CompareResults(lower, {{"x", 0.7500001}}).metrics[0].verdict, Verdict::kRegressed);
  EXPECT_EQ(CompareResults(lower, {{"x", 0.0}}).metrics[0].verdict, Verdict::kImproved);

  const Baseline both = OneMetric(R"(, "direction": "both", "absolute": 0.125)");
  EXPECT_EQ(CompareResults(both, {{"x", 0.625}}).metrics[0].verdict, Verdict::kOk);
  EXPECT_EQ(CompareResults(both, {{"x", 0.6250001}}).metrics[0].verdict, Verdict::kRegressed);
  EXPECT_EQ(CompareResults(both, {{"x", 0.3749999}}).metrics[0].verdict, Verdict::kRegressed);
  EXPECT_EQ(CompareResults(both, {{"x", NAN}}).metrics[0].verdict, Verdict::kRegressed);
  EXPECT_EQ(CompareResults(higher, {{"x", NAN}}).metrics[0].verdict, Verdict::kRegressed);
}

TEST(CompareTest, DefaultRulesByMetricName) {
  const ToleranceRule pra = DefaultRule(kPra, 0.9);
  EXPECT_EQ(pra.direction, Direction::kHigherIsBetter);
  EXPECT_EQ(pra.tolerance.For(0.9), 0.005);
  EXPECT_EQ(DefaultRule("som.arm.phase_purity", 0.7).direction, Direction::kHigherIsBetter);
  EXPECT_EQ(DefaultRule("som.arm.quantization_error", 1.0).direction, Direction::kLowerIsBetter);
  EXPECT_EQ(DefaultRule("som.arm.quantization_error", 2.0).tolerance.For(2.0), 0.1);
  EXPECT_EQ(DefaultRule("stage_seconds.som", 10.0).direction, Direction::kLowerIsBetter);
  EXPECT_EQ(DefaultRule("stage_cpu_seconds.som", 10.0).direction, Direction::kLowerIsBetter);
  EXPECT_EQ(DefaultRule("throughput[stage=som_bmu,threads=2].value", 100.0).direction,
            Direction::kHigherIsBetter);
  EXPECT_EQ(DefaultRule("features.selected", 22).tolerance.For(22), 0.0);
  EXPECT_EQ(DefaultRule("features.selected", 22).direction, Direction::kBoth);
  const std::string run = "prediction.runs[run=R5,context=ctx-no].";
  EXPECT_EQ(DefaultRule(run + "horizons[h=1,method=model].arm_grid_distance", 3.5).direction,
            Direction::kLowerIsBetter);
  EXPECT_EQ(
      DefaultRule(run + "horizons[h=1,method=model].arm_grid_distance", 3.5).tolerance.For(3.5),
      0.02);
  EXPECT_EQ(DefaultRule(run + "imagination.esn_steps_until_wrong", 4.6).tolerance.For(4.6), 0.05);
  EXPECT_EQ(DefaultRule(run + "imagination.esn_in_order_fraction", 0.5).direction,
            Direction::kHigherIsBetter);
  // A baseline without tolerances uses exactly these defaults.
  const Baseline baseline = ParseBaseline(
      nlohmann::json::parse(R"({"metrics": [{"path": "a.pra", "value": 0.5}]})"), "b");
  EXPECT_TRUE(baseline.metrics[0].default_rule);
  EXPECT_EQ(baseline.metrics[0].rule.tolerance.absolute, 0.005);
}

TEST(CompareTest, UnsetBaselineValueIsReportedNotFailed) {
  const Baseline empty = ParseBaseline(MakeBaselineTemplate({kPra}, "empty"), "t");
  const Comparison comparison = CompareResults(empty, Results());
  EXPECT_FALSE(comparison.Failed());
  EXPECT_EQ(comparison.metrics[0].verdict, Verdict::kUnset);
  EXPECT_NE(FormatComparison(comparison).find("--update"), std::string::npos);
}

TEST(CompareTest, UpdateRecordsValuesAndSource) {
  const Baseline baseline = SelfBaseline();
  EXPECT_EQ(baseline.document["source"]["git_commit"], Results()["meta"]["git_commit"]);
  EXPECT_EQ(baseline.metrics[0].value, 4200);
  nlohmann::json results = Results();
  results.erase("esn");
  EXPECT_THROW(UpdateBaseline(baseline, results, "r.json"), InputError);
}

TEST(CompareTest, MalformedBaselinesAreRejected) {
  const char* bad[] = {
      R"([1, 2])",
      R"({"metrics": 3})",
      R"({"format": "other", "metrics": []})",
      R"({"format_version": 2, "metrics": []})",
      R"({"metrics": [{"value": 1}]})",
      R"({"metrics": [{"path": "a..b", "value": 1}]})",
      R"({"metrics": [{"path": "a"}]})",
      R"({"metrics": [{"path": "a", "value": 1, "direction": "up"}]})",
      R"({"metrics": [{"path": "a", "value": 1, "absolute": -1}]})",
      R"({"metrics": [{"path": "a", "value": 1, "relative": "x"}]})",
      R"({"metrics": [{"path": "a", "value": 1, "tolerance": 1}]})",
      R"({"metrics": [{"path": "a", "value": 1}, {"path": "a", "value": 2}]})",
  };
  for (const char* text : bad) {
    EXPECT_THROW(ParseBaseline(nlohmann::json::parse(text), "b.json"), InputError) << text;
  }
  try {
    ParseBaseline(
        nlohmann::json::parse(R"({"metrics": [{"path": "a", "value": 1, "direction": "up"}]})"),
        "b.json");
  } catch (const InputError& e) {
    EXPECT_EQ(
        std::string(e.what()),
        "b.json: metrics[0].direction: expected \"higher\", \"lower\" or \"both\", got \"up\"");
  }
}

TEST(CompareTest, CommittedBaselinesParse) {
  for (const char* path : {"results/baseline.json", "results/baseline-small.json"}) {
    const Baseline baseline = ReadBaseline(path);
    const nlohmann::json results = Results();
    EXPECT_FALSE(baseline.metrics.empty()) << path;
    // Every tracked metric exists in the full fixture, so a complete run can be compared.
    for (const BaselineMetric& metric : baseline.metrics) {
      EXPECT_NE(FindJsonPath(results, metric.path), nullptr) << path << ": " << metric.path;
    }
  }
}

}  // namespace
}  // namespace nicobench::report
