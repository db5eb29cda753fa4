#include "bench/pipeline/esn_grid.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "bench/pipeline/reproduce_config.h"
#include "bench/pipeline/stage_configs.h"
#include "core/common/check.h"
#include "core/esn/reservoir.h"

namespace nicobench::pipeline {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseEsnGrid(nlohmann::json::parse(text), "grid.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(EsnGridTest, ShippedGridHasNineRunsAndFourContexts) {
  const EsnGrid g = LoadEsnGrid("bench/configs/esn_grid.json");
  ASSERT_EQ(g.runs.size(), 9u);
  EXPECT_EQ(g.contexts.size(), 4u);
  EXPECT_EQ(g.runs.size() * g.contexts.size(), 36u);
  // The paper's runs R1, R5, R8, R9 (Table 3).
  const EsnRunSpec& r8 = g.runs[7];
  EXPECT_EQ(r8.name, "R8");
  EXPECT_EQ(r8.reservoir.units, 500);
  EXPECT_DOUBLE_EQ(r8.reservoir.spectral_radius, 0.89);
  EXPECT_DOUBLE_EQ(r8.reservoir.leak, 0.20);
  EXPECT_DOUBLE_EQ(r8.lambda, 1e-7);
  EXPECT_EQ(g.runs[8].reservoir.units, 1000);
  EXPECT_EQ(g.runs[0].reservoir.units, 30);
  EXPECT_EQ(r8.reservoir.run_index, 7u);
  EXPECT_EQ(r8.reservoir.seed, g.seed);
  EXPECT_EQ(g.single_trial_run, "R5");
  EXPECT_EQ(g.stride, 5);
  EXPECT_EQ(g.warmup_steps, 5);
  // Round trip through the JSON writer.
  const EsnGrid again = ParseEsnGrid(EsnGridToJson(g), "again");
  EXPECT_EQ(again.runs.size(), 9u);
  EXPECT_DOUBLE_EQ(again.runs[3].reservoir.leak, g.runs[3].reservoir.leak);
}

// reproduce and study key the split and every reservoir by the run seed, so two seeds draw
// different reservoirs (the study's model axis) and the grid file's seed is not used.
TEST(EsnGridTest, TheRunSeedKeysTheSplitAndEveryReservoir) {
  ReproduceConfig config = PresetConfig("paper");
  config.seed = 7;
  const EsnGrid grid = EsnGridOf(config);
  EXPECT_EQ(grid.seed, 7u);
  for (const EsnRunSpec& run : grid.runs) EXPECT_EQ(run.reservoir.seed, 7u) << run.name;
  config.seed = 8;
  const EsnGrid other = EsnGridOf(config);
  EsnRunSpec r1 = grid.runs.front(), r1_other = other.runs.front();
  EXPECT_NE(esn::ReservoirKey(r1.reservoir.seed, r1.reservoir.run_index),
            esn::ReservoirKey(r1_other.reservoir.seed, r1_other.reservoir.run_index));
  EXPECT_NE(esn::MakeInputMatrix(r1.reservoir, 4), esn::MakeInputMatrix(r1_other.reservoir, 4));
}

TEST(EsnGridTest, DefaultsApply) {
  const EsnGrid g = ParseEsnGrid(
      nlohmann::json::parse(
          R"({"runs": [{"name": "A", "units": 50, "spectral_radius": 0.9, "leak": 0.5, "lambda": 0.001}]})"),
      "g.json");
  EXPECT_EQ(g.contexts.size(), 4u);
  EXPECT_TRUE(g.readout_bias);
  EXPECT_TRUE(g.units_side_by_side);
  EXPECT_EQ(g.single_trial_run, "A");
  EXPECT_DOUBLE_EQ(g.runs[0].reservoir.connectivity, 0.1);
  EXPECT_FALSE(EsnGridToJson(g).contains("units_side_by_side"));
}

// units_side_by_side false round-trips through the written grid.
TEST(EsnGridTest, UnitsOneAfterTheOtherRoundTrip) {
  const EsnGrid g = ParseEsnGrid(nlohmann::json::parse(R"({"units_side_by_side": false,
      "runs": [{"name": "A", "units": 50, "spectral_radius": 0.9, "leak": 0.5, "lambda": 0.001}]})"),
                                 "g.json");
  EXPECT_FALSE(g.units_side_by_side);
  EXPECT_FALSE(ParseEsnGrid(EsnGridToJson(g), "back.json").units_side_by_side);
}

TEST(EsnGridTest, BadKeysAndValuesNameFileAndKey) {
  const std::string run =
      R"({"name": "A", "units": 50, "spectral_radius": 0.9, "leak": 0.5, "lambda": 0.001})";
  EXPECT_NE(ErrorOf(R"({"runs": [)" + run + R"(], "sed": 1})").find("grid.json: sed: unknown key"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf(
          R"({"runs": [{"name": "A", "units": 0, "spectral_radius": 0.9, "leak": 0.5, "lambda": 0.1}]})")
          .find("grid.json: runs[0].units"),
      std::string::npos);
  EXPECT_NE(
      ErrorOf(
          R"({"runs": [{"name": "A", "units": 5, "spectral_radius": 0.9, "leak": 1.5, "lambda": 0.1}]})")
          .find("runs[0].leak: expected in (0, 1]"),
      std::string::npos);
  EXPECT_NE(ErrorOf(R"({"runs": [{"name": "A", "units": 5, "spectral_radius": 0.9, "leak": 0.5}]})")
                .find("runs[0].lambda: missing"),
            std::string::npos);
  EXPECT_NE(
      ErrorOf(R"({"runs": [)" + run + R"(], "contexts": ["ctx-no", "ctx-x"]})").find("contexts[1]"),
      std::string::npos);
  EXPECT_NE(ErrorOf(R"({"runs": [)" + run + "," + run + "]}").find("used twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"runs": []})").find("runs"), std::string::npos);
  EXPECT_NE(ErrorOf(R"({"runs": [)" + run + R"(], "train_fraction": 1.2})").find("train_fraction"),
            std::string::npos);
  EXPECT_NE(ErrorOf(R"({"runs": [)" + run + R"(], "units_side_by_side": 1})")
                .find("grid.json: units_side_by_side: expected true or false"),
            std::string::npos);
  EXPECT_THROW(LoadEsnGrid("no/such/grid.json"), InputError);
}

}  // namespace
}  // namespace nicobench::pipeline
