#include "core/common/isa.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

namespace nicobench {
namespace {

TEST(IsaTest, ActiveIsaRunsOnThisCpu) {
  const Isa isa = ActiveIsa();
  if (isa == Isa::kV4) {
    EXPECT_TRUE(CpuHasV4());
    EXPECT_TRUE(BuildHasV4Kernels());
  }
  EXPECT_EQ(ActiveIsa(), isa);  // decided once
}

TEST(IsaTest, DefaultsToV4WhereAvailable) {
  const char* forced = std::getenv("NICOBENCH_ISA");
  if (forced != nullptr && *forced != '\0') {
    EXPECT_EQ(std::string(IsaName(ActiveIsa())), forced);
  } else {
    EXPECT_EQ(ActiveIsa(), CpuHasV4() && BuildHasV4Kernels() ? Isa::kV4 : Isa::kV3);
  }
}

TEST(IsaTest, Names) {
  EXPECT_STREQ(IsaName(Isa::kV3), "v3");
  EXPECT_STREQ(IsaName(Isa::kV4), "v4");
}

}  // namespace
}  // namespace nicobench
