#include "core/common/check.h"

#include <gtest/gtest.h>

namespace nicobench {
namespace {

TEST(CheckTest, ThrowUnlessPassesWhenConditionHolds) {
  EXPECT_NO_THROW(NB_THROW_UNLESS(1 + 1 == 2, "never shown"));
}

TEST(CheckTest, ThrowUnlessThrowsInputErrorWithStreamedMessage) {
  const int rows = -3;
  try {
    NB_THROW_UNLESS(rows > 0, "config.toml: som.rows: expected > 0, got " << rows);
    FAIL() << "no exception";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "config.toml: som.rows: expected > 0, got -3");
  }
}

TEST(CheckTest, DemandThrowsInternalErrorNamingConditionAndPlace) {
  try {
    NB_DEMAND(2 < 1);
    FAIL() << "no exception";
  } catch (const InternalError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("2 < 1"), std::string::npos) << message;
    EXPECT_NE(message.find("check_test.cc"), std::string::npos) << message;
  }
}

TEST(CheckTest, InputErrorIsNotAnInternalError) {
  EXPECT_THROW(NB_THROW_UNLESS(false, "x"), InputError);
  EXPECT_THROW(NB_DEMAND(false), InternalError);
}

}  // namespace
}  // namespace nicobench
