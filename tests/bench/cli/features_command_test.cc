// Runs `nicobench features` on a small synthetic HDF5 dataset written with DatasetWriter:
// features.json and dendrogram.png appear, the selection is the planted one, and bad input
// ends with "error: ..." and exit code 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/common/random.h"
#include "datasets/dataset_io.h"
#include "datasets/schema.h"
#include "tests/bench/cli/run_nicobench.h"
#include "tests/bench/cli/synthetic_dataset.h"

namespace nicobench {
namespace {

using nicobench::test::CommandResult;
using nicobench::test::RunNicobench;
using nicobench::test::WriteSyntheticDataset;

class FeaturesCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // One directory per test: ctest runs the tests of this file in parallel processes.
    dir_ = std::filesystem::temp_directory_path() /
           ("nicobench_features_command_test_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + "_" +
            std::to_string(getpid()));
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::filesystem::path dir_;
};

TEST_F(FeaturesCommandTest, WritesFeaturesJsonAndDendrogram) {
  WriteSyntheticDataset(dir_ / "data.h5", 70, 1.0);
  const CommandResult run = RunNicobench("features --dataset " + (dir_ / "data.h5").string() +
                                         " --out " + (dir_ / "out").string() + " --threads 2");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("3 arm, 2 hand, 1 context"), std::string::npos) << run.output;

  std::ifstream json_file(dir_ / "out" / "features.json");
  ASSERT_TRUE(json_file.good());
  const nlohmann::json doc = nlohmann::json::parse(json_file);
  EXPECT_EQ(doc["format"], "nicobench.features");
  EXPECT_EQ(doc["tau"], 0.7);
  EXPECT_EQ(doc["candidates"].size(), 57u);
  EXPECT_EQ(doc["Z"].size(), 56u);
  EXPECT_EQ(doc["counts"]["arm"], 3);
  EXPECT_EQ(doc["counts"]["hand"], 2);
  EXPECT_EQ(doc["selected"]["arm"].size(), 3u);
  EXPECT_EQ(doc["windowing"]["width"], 30);
  // 10 trials per action, each of 40..79 frames.
  const auto& stratified = doc["windowing"]["stratified_per_action"];
  ASSERT_EQ(stratified.size(), 7u);
  for (const auto& count : stratified) EXPECT_EQ(count, stratified[0]);

  std::ifstream png(dir_ / "out" / "dendrogram.png", std::ios::binary);
  ASSERT_TRUE(png.good());
  std::array<char, 8> signature{};
  png.read(signature.data(), signature.size());
  EXPECT_EQ(std::string(signature.data() + 1, 3), "PNG");
}

TEST_F(FeaturesCommandTest, MissingDatasetIsAnError) {
  const CommandResult run = RunNicobench("features --dataset " + (dir_ / "none.h5").string() +
                                         " --out " + (dir_ / "out").string());
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_EQ(run.output.rfind("error: ", 0), 0u) << run.output;
  EXPECT_NE(run.output.find("none.h5"), std::string::npos) << run.output;
}

TEST_F(FeaturesCommandTest, BadTauIsAnError) {
  WriteSyntheticDataset(dir_ / "data.h5", 7, 1.0);
  const CommandResult run = RunNicobench("features --dataset " + (dir_ / "data.h5").string() +
                                         " --out " + (dir_ / "out").string() + " --tau -1");
  EXPECT_EQ(run.exit_code, 2) << run.output;
  EXPECT_NE(run.output.find("tau"), std::string::npos) << run.output;
}

}  // namespace
}  // namespace nicobench
