// The pure parts of `nicobench bench`: option parsing, the median, the ridge FLOP count.
#include "bench/pipeline/stage_bench.h"

#include <gtest/gtest.h>

#include "core/common/check.h"

namespace nicobench::pipeline {
namespace {

TEST(StageBenchTest, ParsesStagesInRunOrderWithoutDuplicates) {
  EXPECT_EQ(ParseBenchStages("ridge, correlation,ridge", "--stages"),
            (std::vector<std::string>{"correlation", "ridge"}));
  EXPECT_EQ(ParseBenchStages("snapshots,correlation,som,som_bmu,esn,ridge,generate", "--stages"),
            BenchStageNames());
}

TEST(StageBenchTest, RejectsUnknownOrEmptyStages) {
  EXPECT_THROW(ParseBenchStages("correlation,gpu", "--stages"), InputError);
  EXPECT_THROW(ParseBenchStages(" , ", "--stages"), InputError);
  try {
    ParseBenchStages("gpu", "--stages");
    FAIL();
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("--stages"), std::string::npos) << what;
    EXPECT_NE(what.find("'gpu'"), std::string::npos) << what;
    EXPECT_NE(what.find("som_bmu"), std::string::npos) << what;
  }
}

TEST(StageBenchTest, ParsesThreadLists) {
  EXPECT_EQ(ParseThreadsList("1,2", "--threads-list"), (std::vector<int>{1, 2}));
  EXPECT_EQ(ParseThreadsList("2, 1,2", "--threads-list"), (std::vector<int>{2, 1}));
  EXPECT_THROW(ParseThreadsList("0,2", "--threads-list"), InputError);
  EXPECT_THROW(ParseThreadsList("1,2x", "--threads-list"), InputError);
  EXPECT_THROW(ParseThreadsList("", "--threads-list"), InputError);
}

TEST(StageBenchTest, MedianOfOddAndEvenCounts) {
  EXPECT_DOUBLE_EQ(Median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_DOUBLE_EQ(Median({4.0, 1.0, 3.0, 2.0}), 2.5);
  EXPECT_DOUBLE_EQ(Median({7.0}), 7.0);
}

TEST(StageBenchTest, RidgeFlopsAreCholeskyPlusTwoSolvesPerColumn) {
  // n = 3, c = 2: 27 / 3 + 2 * 9 * 2 = 45.
  EXPECT_DOUBLE_EQ(RidgeSolveFlops(3, 2), 45.0);
  EXPECT_NEAR(RidgeSolveFlops(1001, 27) / 1e9, 0.3343 + 0.0541, 1e-3);
}

}  // namespace
}  // namespace nicobench::pipeline
