#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "bench/pipeline/reproduce.h"
#include "tests/datasets/test_directory.h"

namespace nicobench::pipeline {
namespace {

namespace fs = std::filesystem;

class LatestLinkTest : public testing::TempDirTest {};

TEST_F(LatestLinkTest, PointsAtARunInsideResultsWithARelativeLink) {
  const fs::path results = dir_ / "results";
  fs::create_directories(results / "runs" / "a");
  fs::create_directories(results / "runs" / "b");
  ASSERT_TRUE(LinkLatestRun(results / "runs" / "a", results));
  EXPECT_EQ(fs::read_symlink(results / "latest"), fs::path("runs/a"));
  ASSERT_TRUE(LinkLatestRun(results / "runs" / "b", results));
  EXPECT_EQ(fs::read_symlink(results / "latest"), fs::path("runs/b"));
  EXPECT_TRUE(fs::is_directory(results / "latest"));
}

TEST_F(LatestLinkTest, LeavesTheLinkAloneForARunElsewhere) {
  const fs::path results = dir_ / "results";
  fs::create_directories(results / "runs" / "a");
  fs::create_directories(dir_ / "elsewhere");
  ASSERT_TRUE(LinkLatestRun(results / "runs" / "a", results));
  // Outside results/, and results/ itself, and a sibling whose name starts like it.
  fs::create_directories(dir_ / "results-old" / "r");
  EXPECT_FALSE(LinkLatestRun(dir_ / "elsewhere", results));
  EXPECT_FALSE(LinkLatestRun(results, results));
  EXPECT_FALSE(LinkLatestRun(dir_ / "results-old" / "r", results));
  EXPECT_FALSE(LinkLatestRun(results / ".." / "elsewhere", results));
  EXPECT_EQ(fs::read_symlink(results / "latest"), fs::path("runs/a"));
}

TEST_F(LatestLinkTest, NoResultsDirectoryMeansNoLink) {
  fs::create_directories(dir_ / "run");
  EXPECT_FALSE(LinkLatestRun(dir_ / "run", dir_ / "results"));
  EXPECT_FALSE(fs::exists(dir_ / "results"));
}

}  // namespace
}  // namespace nicobench::pipeline
