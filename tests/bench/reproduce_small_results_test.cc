// Reads the output of e2e.reproduce_small (a ctest fixture) and checks that the small
// configuration's results.json is complete and valid, and its report renders every table.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "bench/pipeline/stage_bench.h"
#include "bench/report/results_document.h"
#include "bench/report/results_schema.h"

namespace nicobench::report {
namespace {

const std::filesystem::path kRun = NICOBENCH_SMALL_RUN_DIR;

TEST(ReproduceSmallResults, HoldEveryDocumentedKey) {
  const nlohmann::json results = ReadJsonFile(kRun / "results.json");
  std::vector<std::string> missing = MissingResultsKeys(results);
  // The per-rank memory keys and the collectives are written under mpirun only (ctest
  // mpi.reproduce checks them).
  std::erase_if(missing, [](const std::string& key) {
    return key.starts_with("memory.rank") || key.starts_with("communication");
  });
  std::string all;
  for (const std::string& key : missing) all += " " + key;
  EXPECT_TRUE(missing.empty()) << "missing:" << all;
}

// The schema in code covers every key the run wrote: reading and writing again gives the
// file's text.
TEST(ReproduceSmallResults, RoundTripThroughTheSchema) {
  const nlohmann::json results = ReadJsonFile(kRun / "results.json");
  EXPECT_EQ(ToJson(FromJson<Results>(results)).dump(2), results.dump(2));
}

TEST(ReproduceSmallResults, AreValid) {
  const std::vector<std::string> problems = ValidateResults(ReadJsonFile(kRun / "results.json"));
  EXPECT_TRUE(problems.empty()) << problems.front();
}

TEST(ReproduceSmallResults, MeasureEveryStageAtOneAndTwoThreads) {
  const nlohmann::json results = ReadJsonFile(kRun / "results.json");
  for (const std::string& stage : pipeline::BenchStageNames()) {
    int measured = 0;
    for (const auto& entry : results["throughput"]) {
      if (entry["stage"] == stage) {
        ++measured;
        EXPECT_GT(entry["value"].get<double>(), 0.0) << stage;
      }
    }
    // The renderer's threads are process-wide: snapshots are measured once, not scaled.
    EXPECT_EQ(measured, stage == "snapshots" ? 1 : 2) << stage;
    EXPECT_EQ(results["scaling"].contains(stage), stage != "snapshots") << stage;
  }
}

// Each stage is set against the peak of the arithmetic it does: the ESN's training pass
// sums X^T X in float products (the default mixed precision), so SGEMM bounds it.
TEST(ReproduceSmallResults, SetEachStageAgainstThePeakOfItsArithmetic) {
  const nlohmann::json results = ReadJsonFile(kRun / "results.json");
  const std::map<std::string, std::string> bound = {{"correlation", "triad"},
                                                    {"som", "sgemm"},
                                                    {"som_bmu", "sgemm"},
                                                    {"esn", "sgemm"},
                                                    {"ridge", "dgemm"}};
  std::map<std::string, int> seen;
  for (const auto& entry : results["peak_fractions"]) {
    const std::string stage = entry["stage"].get<std::string>();
    ASSERT_TRUE(bound.contains(stage)) << stage;
    EXPECT_EQ(entry["peak"].get<std::string>(), bound.at(stage)) << stage;
    ++seen[stage];
  }
  for (const auto& [stage, peak] : bound) EXPECT_EQ(seen[stage], 2) << stage;
}

// The throughput section times the run's own stages: its configuration, read from the
// artifacts it timed, is the one the accuracy sections report.
TEST(ReproduceSmallResults, ThroughputRunsOnTheAccuracyConfiguration) {
  const nlohmann::json results = ReadJsonFile(kRun / "results.json");
  const nlohmann::json& tc = results.at("throughput_config");
  const nlohmann::json& config = results.at("meta").at("config");
  EXPECT_EQ(tc.at("tau"), results.at("features").at("tau"));
  EXPECT_EQ(tc.at("tau"), config.at("features").at("tau"));
  EXPECT_EQ(tc.at("windows").at("length"), results.at("windows").at("length"));
  EXPECT_EQ(tc.at("windows").at("stride"), results.at("windows").at("stride"));
  EXPECT_EQ(tc.at("windows"), config.at("windows"));
  for (const char* map : {"arm", "hand"}) {
    for (const char* size : {"rows", "cols"}) {
      EXPECT_EQ(tc.at("som").at(map).at(size), results.at("som").at(map).at(size)) << map;
      EXPECT_EQ(tc.at("som").at(map).at(size), config.at("som").at(map).at(size)) << map;
    }
  }
  EXPECT_EQ(tc.at("som").at("epochs"), config.at("som").at("epochs"));
  // The small preset's own sizes, not the paper's.
  EXPECT_EQ(tc.at("som").at("arm").at("rows"), 20);
  EXPECT_EQ(tc.at("som").at("hand").at("rows"), 12);
  // The ESN and ridge measurements train runs of the accuracy grid.
  int esn_matches = 0, ridge_matches = 0;
  for (const auto& run : results.at("esn").at("runs")) {
    esn_matches += run.at("run") == tc.at("esn").at("run") && run.at("context") == "ctx-no";
    ridge_matches +=
        run.at("run") == tc.at("ridge").at("run") && run.at("N") == tc.at("ridge").at("N");
  }
  EXPECT_EQ(esn_matches, 1);
  EXPECT_GE(ridge_matches, 1);
  EXPECT_EQ(tc.at("esn").at("run"), results.at("single_trial").at("run"));
  // The slice: the run's first trials, as many as configured or the run has.
  const nlohmann::json& slice = tc.at("slice");
  const std::int64_t trials = results.at("dataset").at("trials").get<std::int64_t>();
  EXPECT_EQ(slice.at("run_trials"), trials);
  EXPECT_EQ(slice.at("trials").get<std::int64_t>(),
            std::min(trials, config.at("throughput").at("slice_trials").get<std::int64_t>()));
  EXPECT_LE(slice.at("frames").get<std::int64_t>(),
            results.at("dataset").at("frames").get<std::int64_t>());
  EXPECT_LE(slice.at("windows").get<std::int64_t>(),
            results.at("windows").at("total").get<std::int64_t>());
}

TEST(ReproduceSmallResults, ReportRendersEveryTable) {
  std::ifstream in(kRun / "report.md");
  std::stringstream text;
  text << in.rdbuf();
  for (const char* heading :
       {"(paper Table 1)", "Table 2:", "Table 3:", "**R5 ctx-no**", "**R5 ctx-all**",
        "## Throughput and scaling", "Every stage but generate ran on the run's first"}) {
    EXPECT_NE(text.str().find(heading), std::string::npos) << heading;
  }
  EXPECT_EQ(text.str().find("_not run_"), std::string::npos);
}

}  // namespace
}  // namespace nicobench::report
