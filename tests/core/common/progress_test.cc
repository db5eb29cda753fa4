#include "core/common/progress.h"

#include <gtest/gtest.h>

namespace nicobench {
namespace {

TEST(ProgressTest, LineShowsCountsRateAndEta) {
  Progress progress("generate", 100, "trials", /*enabled=*/false);
  progress.Advance(25);
  const std::string line = progress.Line();
  EXPECT_NE(line.find("generate  25/100 trials"), std::string::npos) << line;
  EXPECT_NE(line.find("trials/s"), std::string::npos) << line;
  EXPECT_NE(line.find("ETA"), std::string::npos) << line;
}

TEST(ProgressTest, CountsFromManyThreads) {
  Progress progress("x", 1000, "items", false);
#pragma omp parallel for num_threads(2)
  for (int i = 0; i < 1000; ++i) progress.Advance();
  EXPECT_EQ(progress.done(), 1000);
  EXPECT_EQ(progress.Line().find("ETA"), std::string::npos);  // done: elapsed, no ETA
}

}  // namespace
}  // namespace nicobench
