#include "core/common/parallelism.h"

#include <gtest/gtest.h>

#include "core/common/check.h"

namespace nicobench {
namespace {

TEST(ParallelismTest, ExplicitCountIsKept) {
  EXPECT_EQ(Parallelism(1).num_threads(), 1);
  EXPECT_EQ(Parallelism(2).num_threads(), 2);
  EXPECT_EQ(Parallelism::Serial().num_threads(), 1);
}

TEST(ParallelismTest, ZeroMeansAllHardwareThreads) {
  EXPECT_EQ(Parallelism(0).num_threads(), HardwareThreads());
  EXPECT_GE(HardwareThreads(), 1);
}

TEST(ParallelismTest, NegativeCountIsAnInputError) {
  try {
    Parallelism p(-1);
    FAIL() << "accepted -1";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "threads: expected >= 0 (0 = all cores), got -1");
  }
}

}  // namespace
}  // namespace nicobench
