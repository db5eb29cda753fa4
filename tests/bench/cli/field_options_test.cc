#include "bench/cli/field_options.h"

#include <gtest/gtest.h>

#include "core/common/check.h"

namespace nicobench::cli {
namespace {

TEST(FieldOptionsTest, LeadingFieldBecomesTheFlag) {
  EXPECT_EQ(WithOptionName("workers: expected >= 1, got 0", {{"workers", "--threads"}}),
            "--threads: expected >= 1, got 0");
  // Only the whole leading field: "trial" must not rewrite "trials:".
  EXPECT_EQ(WithOptionName("trials: expected >= 1", {{"trial", "--trial"}}),
            "trials: expected >= 1");
  // A field named later in the message (a file path first) stays.
  EXPECT_EQ(WithOptionName("cfg.json: trials: bad", {{"trials", "--trials"}}),
            "cfg.json: trials: bad");
}

TEST(FieldOptionsTest, RethrowsInputErrorsMappedAndOthersUnchanged) {
  try {
    WithFieldOptions({{"size", "--size"}},
                     [] { NB_THROW_UNLESS(false, "size: expected WIDTHxHEIGHT"); });
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--size: expected WIDTHxHEIGHT");
  }
  EXPECT_THROW(WithFieldOptions({{"size", "--size"}}, [] { throw std::runtime_error("x"); }),
               std::runtime_error);
  EXPECT_NO_THROW(WithFieldOptions({}, [] {}));
}

}  // namespace
}  // namespace nicobench::cli
