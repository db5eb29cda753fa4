#include "bench/report/results_schema.h"

#include <gtest/gtest.h>

#include "bench/report/results_document.h"

namespace nicobench::report {
namespace {

nlohmann::json Fixture() { return ReadJsonFile("tests/testdata/results_full.json"); }

TEST(ResultsSchemaTest, ReadThenWriteGivesTheSameText) {
  const nlohmann::json document = Fixture();
  const Results results = FromJson<Results>(document);
  EXPECT_EQ(ToJson(results).dump(2), document.dump(2));
  // And once more: writing what was read is a fixed point.
  EXPECT_EQ(ToJson(FromJson<Results>(ToJson(results))).dump(2), document.dump(2));
}

TEST(ResultsSchemaTest, WrittenSectionsKeepTheirKeysAndTypes) {
  Results results;
  EsnSection& esn = results.esn.emplace();
  esn.train_trials = 224;
  esn.runs.emplace().push_back({.run = "R5", .N = 300, .context = "ctx-no", .pra = 0.5});
  results.scaling = std::map<std::string, double>{{"som", 1.9}};
  const nlohmann::json j = ToJson(results);
  // Only the fields that hold a value are written; integers stay integers.
  EXPECT_EQ(j.dump(), R"({"esn":{"runs":[{"N":300,"context":"ctx-no","pra":0.5,"run":"R5"}],)"
                      R"("train_trials":224},"scaling":{"som":1.9}})");
  EXPECT_FALSE(j.contains("dataset"));
  EXPECT_TRUE(j["esn"]["train_trials"].is_number_integer());
}

TEST(ResultsSchemaTest, ReadingIsLenientPerField) {
  nlohmann::json document = Fixture();
  document["som"]["arm"] = "oops";
  document["single_trial"]["steps"] = nullptr;
  document["esn"]["runs"] = {1, {{"run", "R1"}, {"pra", "high"}}};
  document["dataset"]["trials"] = 12.5;  // not an integer
  const Results results = FromJson<Results>(document);
  ASSERT_TRUE(results.som.has_value());
  EXPECT_FALSE(results.som->arm.has_value());
  EXPECT_TRUE(results.som->hand.has_value());
  EXPECT_FALSE(results.single_trial->steps.has_value());
  EXPECT_EQ(results.single_trial->unique_neurons, 44);
  ASSERT_EQ(results.esn->runs->size(), 2u);  // a stray element is an empty row
  EXPECT_FALSE((*results.esn->runs)[0].run.has_value());
  EXPECT_EQ((*results.esn->runs)[1].run, "R1");
  EXPECT_FALSE((*results.esn->runs)[1].pra.has_value());
  EXPECT_FALSE(results.dataset->trials.has_value());
  EXPECT_TRUE(results.dataset->frames.has_value());
  // Not an object at all: every section empty, no exception.
  EXPECT_FALSE(FromJson<Results>(nlohmann::json::array()).esn.has_value());
  EXPECT_FALSE(FromJson<Results>(nullptr).meta.has_value());
}

}  // namespace
}  // namespace nicobench::report
