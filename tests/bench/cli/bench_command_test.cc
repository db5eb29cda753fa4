// Runs `nicobench bench` on a small synthetic dataset: results.json has a throughput entry
// per stage and thread count and a positive speed-up per stage, --into merges into an
// existing results.json, and bad options end with "error: ..." and exit code 2.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "core/common/random.h"
#include "datasets/dataset_io.h"
#include "datasets/schema.h"
#include "tests/bench/cli/run_nicobench.h"
#include "tests/bench/cli/synthetic_dataset.h"
#include "tests/datasets/test_directory.h"

namespace nicobench {
namespace {

using nicobench::test::CommandResult;
using nicobench::test::RunNicobench;
using nicobench::test::WriteSyntheticDataset;

nlohmann::json ReadJson(const std::filesystem::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << path;
  return nlohmann::json::parse(in);
}

class BenchCommandTest : public testing::TempDirTest {};

TEST_F(BenchCommandTest, WritesThroughputAndScalingForBothThreadCounts) {
  WriteSyntheticDataset(Path("data.h5"), 35, 0.1);
  const CommandResult run =
      RunNicobench("bench --dataset " + Path("data.h5").string() +
                   " --preset small --repetitions 1 --threads-list 1,2"
                   " --stages correlation,som,som_bmu,esn,ridge"
                   " --out " +
                   Path("out").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("speed-up"), std::string::npos) << run.output;

  const nlohmann::json doc = ReadJson(Path("out") / "results.json");
  ASSERT_TRUE(doc.contains("meta")) << doc.dump(2);
  EXPECT_EQ(doc["meta"]["config"]["repetitions"], 1);
  // The stages ran with the chosen preset's configuration: the small maps.
  EXPECT_EQ(doc["throughput_config"]["som"]["arm"]["rows"], 20) << doc.dump(2);
  EXPECT_EQ(doc["throughput_config"]["som"]["hand"]["cols"], 12) << doc.dump(2);
  ASSERT_TRUE(doc["throughput"].is_array());
  const std::vector<std::string> stages = {"correlation", "som", "som_bmu", "esn", "ridge"};
  ASSERT_EQ(doc["throughput"].size(), 2 * stages.size()) << doc["throughput"].dump(2);
  std::set<std::pair<std::string, int>> seen;
  for (const nlohmann::json& e : doc["throughput"]) {
    ASSERT_TRUE(e["stage"].is_string() && e["unit"].is_string() && e["threads"].is_number_integer())
        << e.dump();
    EXPECT_GT(e["value"].get<double>(), 0.0) << e.dump();
    EXPECT_EQ(e["repetitions"], 1) << e.dump();
    // The whole measurement holds its timed repetition.
    EXPECT_GE(e["wall_seconds"].get<double>(), e["seconds"][0].get<double>()) << e.dump();
    seen.insert({e["stage"].get<std::string>(), e["threads"].get<int>()});
  }
  for (const std::string& stage : stages) {
    EXPECT_TRUE(seen.count({stage, 1})) << stage;
    EXPECT_TRUE(seen.count({stage, 2})) << stage;
    ASSERT_TRUE(doc["scaling"].contains(stage)) << doc["scaling"].dump();
    EXPECT_GT(doc["scaling"][stage].get<double>(), 0.0) << stage;
    // The speed-up is the ratio of the two medians.
    double one = 0, two = 0;
    for (const nlohmann::json& e : doc["throughput"]) {
      if (e["stage"] == stage) (e["threads"] == 1 ? one : two) = e["value"].get<double>();
    }
    EXPECT_NEAR(doc["scaling"][stage].get<double>(), two / one, 1e-9 * two / one) << stage;
  }
}

TEST_F(BenchCommandTest, TimesTheStagesOnTheFirstTrialsOfTheDataset) {
  WriteSyntheticDataset(Path("data.h5"), 35, 0.1);
  const Dataset dataset = ReadDataset(Path("data.h5"));
  std::int64_t frames = 0;
  for (int t = 0; t < 14; ++t) frames += dataset.header.trials[t].length;
  for (const char* out : {"a", "b"}) {
    const CommandResult run = RunNicobench(
        "bench --dataset " + Path("data.h5").string() +
        " --preset small --repetitions 1 --threads-list 1 --stages correlation,som --no-peaks"
        " --slice-trials 14 --out " +
        Path(out).string());
    ASSERT_EQ(run.exit_code, 0) << run.output;
  }
  const nlohmann::json a = ReadJson(Path("a") / "results.json");
  const nlohmann::json b = ReadJson(Path("b") / "results.json");
  const nlohmann::json& slice = a["throughput_config"]["slice"];
  EXPECT_EQ(slice["trials"], 14) << slice.dump();
  EXPECT_EQ(slice["run_trials"], 35) << slice.dump();
  EXPECT_EQ(slice["frames"], frames) << slice.dump();
  EXPECT_GT(slice["windows"].get<int>(), 0) << slice.dump();
  EXPECT_EQ(b["throughput_config"]["slice"], slice);  // the same slice every time
  EXPECT_EQ(a["meta"]["config"]["slice_trials"], 14);
  EXPECT_GE(a["throughput_config"]["setup_seconds"].get<double>(), 0.0);
  EXPECT_FALSE(a["throughput_config"].contains("peaks_seconds"));  // --no-peaks

  // 0: every trial.
  const CommandResult all = RunNicobench("bench --dataset " + Path("data.h5").string() +
                                         " --preset small --repetitions 1 --threads-list 1"
                                         " --stages correlation --no-peaks --slice-trials 0"
                                         " --out " +
                                         Path("all").string());
  ASSERT_EQ(all.exit_code, 0) << all.output;
  const nlohmann::json whole = ReadJson(Path("all") / "results.json");
  EXPECT_EQ(whole["throughput_config"]["slice"]["trials"], 35);
  EXPECT_EQ(whole["throughput_config"]["slice"]["frames"], dataset.header.frame_count);
}

TEST_F(BenchCommandTest, IntoMergesIntoAnExistingResultsJson) {
  WriteSyntheticDataset(Path("data.h5"), 14, 0.1);
  {
    std::ofstream out(Path("results.json"));
    out << R"({"meta": {"seed": 9}, "features": {"arm": 3}, "scaling": {"old": 1.5}})";
  }
  const CommandResult run =
      RunNicobench("bench --dataset " + Path("data.h5").string() +
                   " --repetitions 1 --stages correlation --into " + Path("results.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json doc = ReadJson(Path("results.json"));
  EXPECT_EQ(doc["meta"]["seed"], 9);  // kept
  EXPECT_EQ(doc["features"]["arm"], 3);
  ASSERT_EQ(doc["throughput"].size(), 2u);
  EXPECT_EQ(doc["throughput"][0]["stage"], "correlation");
  EXPECT_EQ(doc["throughput"][0]["unit"], "GB/s");
  EXPECT_FALSE(doc["scaling"].contains("old"));  // replaced, not mixed
  EXPECT_GT(doc["scaling"]["correlation"].get<double>(), 0.0);
}

TEST_F(BenchCommandTest, SnapshotsAreMeasuredAtOneThreadOrSkipped) {
  WriteSyntheticDataset(Path("data.h5"), 7, 0.1, /*renderable=*/true);
  const CommandResult run =
      RunNicobench("bench --dataset " + Path("data.h5").string() +
                   " --repetitions 1 --stages snapshots --out " + Path("out").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json doc = ReadJson(Path("out") / "results.json");
  if (doc["meta"]["config"].contains("skipped")) {
    EXPECT_TRUE(doc["meta"]["config"]["skipped"].contains("snapshots"));
    EXPECT_TRUE(doc["throughput"].empty());
  } else {
    ASSERT_EQ(doc["throughput"].size(), 1u) << doc.dump(2);
    EXPECT_EQ(doc["throughput"][0]["threads"], 1);
    EXPECT_EQ(doc["throughput"][0]["unit"], "frames/s");
    EXPECT_GT(doc["throughput"][0]["value"].get<double>(), 0.0);
  }
  EXPECT_FALSE(doc["scaling"].contains("snapshots"));
}

TEST_F(BenchCommandTest, BadStageIsAnError) {
  WriteSyntheticDataset(Path("data.h5"), 7, 0.1);
  const CommandResult run =
      RunNicobench("bench --dataset " + Path("data.h5").string() +
                   " --stages correlation,warp --out " + Path("out").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_EQ(run.output.rfind("error: ", 0), 0u) << run.output;
  EXPECT_NE(run.output.find("--stages"), std::string::npos) << run.output;
  EXPECT_NE(run.output.find("warp"), std::string::npos) << run.output;
  EXPECT_FALSE(std::filesystem::exists(Path("out") / "results.json"));
}

TEST_F(BenchCommandTest, BadThreadsListAndMissingDatasetAreErrors) {
  WriteSyntheticDataset(Path("data.h5"), 7, 0.1);
  const CommandResult threads =
      RunNicobench("bench --dataset " + Path("data.h5").string() + " --threads-list 1,zero --out " +
                   Path("out").string());
  EXPECT_EQ(threads.exit_code, 2) << threads.output;
  EXPECT_NE(threads.output.find("--threads-list"), std::string::npos) << threads.output;
  const CommandResult slice = RunNicobench("bench --dataset " + Path("data.h5").string() +
                                           " --slice-trials -1 --out " + Path("out").string());
  EXPECT_EQ(slice.exit_code, 2) << slice.output;
  EXPECT_EQ(slice.output.rfind("error: ", 0), 0u) << slice.output;
  EXPECT_NE(slice.output.find("--slice-trials"), std::string::npos) << slice.output;
  const CommandResult missing = RunNicobench("bench --dataset " + Path("none.h5").string() +
                                             " --out " + Path("out").string());
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("none.h5"), std::string::npos) << missing.output;
}

}  // namespace
}  // namespace nicobench
