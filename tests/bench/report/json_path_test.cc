#include "bench/report/json_path.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "core/common/check.h"

namespace nicobench::report {
namespace {

const nlohmann::json kDoc = nlohmann::json::parse(R"({
  "som": {"arm": {"phase_purity": 0.74}},
  "esn": {"runs": [
    {"run": "R1", "context": "ctx-no", "pra": 0.73},
    {"run": "R5", "context": "ctx-no", "pra": 0.94},
    {"run": "R5", "context": "ctx-all", "pra": 0.95}]},
  "throughput": [{"stage": "som_bmu", "threads": 1, "value": 10}, {"stage": "som_bmu", "threads": 2, "value": 19}],
  "names": ["a", "b"]
})");

TEST(JsonPathTest, FindsKeysSelectorsIndicesAndPointers) {
  ASSERT_NE(FindJsonPath(kDoc, "som.arm.phase_purity"), nullptr);
  EXPECT_EQ(*FindJsonPath(kDoc, "som.arm.phase_purity"), 0.74);
  EXPECT_EQ(*FindJsonPath(kDoc, "esn.runs[run=R5,context=ctx-all].pra"), 0.95);
  EXPECT_EQ(*FindJsonPath(kDoc, "esn.runs[1].pra"), 0.94);
  EXPECT_EQ(*FindJsonPath(kDoc, "throughput[stage=som_bmu,threads=2].value"), 19);
  EXPECT_EQ(*FindJsonPath(kDoc, "names[1]"), "b");
  EXPECT_EQ(*FindJsonPath(kDoc, "/esn/runs/0/pra"), 0.73);
}

TEST(JsonPathTest, MissingStepsGiveNull) {
  EXPECT_EQ(FindJsonPath(kDoc, "som.hand.phase_purity"), nullptr);
  EXPECT_EQ(FindJsonPath(kDoc, "esn.runs[run=R9,context=ctx-no].pra"), nullptr);
  EXPECT_EQ(FindJsonPath(kDoc, "esn.runs[7].pra"), nullptr);
  EXPECT_EQ(FindJsonPath(kDoc, "som.arm.phase_purity.deeper"), nullptr);
  EXPECT_EQ(FindJsonPath(kDoc, "/esn/runs/9"), nullptr);
}

TEST(JsonPathTest, AmbiguousSelectorAndBadSyntaxThrow) {
  EXPECT_THROW(FindJsonPath(kDoc, "esn.runs[run=R5].pra"), InputError);
  for (const char* bad :
       {"", "som..arm", "som.arm[", "esn.runs[run].pra", "esn.runs[]", "som.arm]", "/a/~2"}) {
    EXPECT_THROW(ValidateJsonPath(bad), InputError) << bad;
  }
  EXPECT_NO_THROW(ValidateJsonPath("esn.runs[run=R5,context=ctx-no].pra"));
}

TEST(JsonPathTest, LeafName) {
  EXPECT_EQ(JsonPathLeafName("esn.runs[run=R5,context=ctx-no].pra"), "pra");
  EXPECT_EQ(JsonPathLeafName("som.arm.phase_purity"), "phase_purity");
  EXPECT_EQ(JsonPathLeafName("/som/arm/active"), "active");
}

}  // namespace
}  // namespace nicobench::report
