// Reads the output of e2e.reproduce_small (a ctest fixture) and checks that the small
// configuration's results.json is complete and valid, and its report renders every table.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "bench/pipeline/stage_bench.h"
#include "bench/report/results_document.h"

namespace nicobench::report {
namespace {

const std::filesystem::path kRun = NICOBENCH_SMALL_RUN_DIR;

TEST(ReproduceSmallResults, HoldEveryDocumentedKey) {
  const nlohmann::json results = ReadJsonFile(kRun / "results.json");
  const std::vector<std::string> missing = MissingResultsKeys(results);
  std::string all;
  for (const std::string& key : missing) all += " " + key;
  EXPECT_TRUE(missing.empty()) << "missing:" << all;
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

TEST(ReproduceSmallResults, ReportRendersEveryTable) {
  std::ifstream in(kRun / "report.md");
  std::stringstream text;
  text << in.rdbuf();
  for (const char* heading : {"(paper Table 1)", "Table 2:", "Table 3:", "## Throughput and scaling"}) {
    EXPECT_NE(text.str().find(heading), std::string::npos) << heading;
  }
  EXPECT_EQ(text.str().find("_not run_"), std::string::npos);
}

}  // namespace
}  // namespace nicobench::report
