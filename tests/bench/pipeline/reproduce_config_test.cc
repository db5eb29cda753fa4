#include "bench/pipeline/reproduce_config.h"

#include <gtest/gtest.h>

#include "core/common/check.h"

namespace nicobench::pipeline {
namespace {

std::string ErrorOf(const std::string& text) {
  try {
    ParseReproduceConfig(text, "cfg.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ReproduceConfigTest, PaperPresetHasThePapersParameters) {
  const ReproduceConfig c = PresetConfig("paper");
  EXPECT_EQ(c.trials, 4200);
  EXPECT_EQ(c.seed, 0u);
  EXPECT_DOUBLE_EQ(c.tau, 0.7);
  EXPECT_EQ(c.window_length, 30);
  EXPECT_EQ(c.window_stride, 15);
  EXPECT_EQ(c.arm_grid.rows, 35);
  EXPECT_EQ(c.hand_grid.cols, 18);
  EXPECT_EQ(c.esn_grid, "bench/configs/esn_grid.json");
  EXPECT_TRUE(c.bench);
  EXPECT_EQ(c.bench_repetitions, 2);
  EXPECT_FALSE(c.bench_warmup);
  EXPECT_EQ(c.bench_generate_trials, 28);
  EXPECT_EQ(c.bench_generate_repetitions, 1);
  EXPECT_EQ(c.bench_slice_trials, 588);
}

TEST(ReproduceConfigTest, FileOverridesItsPreset) {
  const ReproduceConfig c = ParseReproduceConfig(
      R"({"preset": "small", "trials": 140, "som": {"arm": {"rows": 9}}})", "cfg.json");
  EXPECT_EQ(c.preset, "small");
  EXPECT_EQ(c.trials, 140);
  EXPECT_EQ(c.arm_grid.rows, 9);
  EXPECT_EQ(c.arm_grid.cols, PresetConfig("small").arm_grid.cols);
}

TEST(ReproduceConfigTest, RoundTripsThroughJson) {
  const ReproduceConfig c = PresetConfig("small");
  const ReproduceConfig again = ParseReproduceConfig(c.ToJson().dump(), "cfg.json");
  EXPECT_EQ(again.ToJson(), c.ToJson());
}

TEST(ReproduceConfigTest, BadInputNamesFileAndKey) {
  EXPECT_EQ(ErrorOf(R"({"som": {"arm": {"rows": -3}}})"),
            "cfg.json: som.arm.rows: expected an integer in [1, 200], got -3");
  EXPECT_EQ(ErrorOf(R"({"features": {"tau": 2.5}})"),
            "cfg.json: features.tau: expected a number in (0, 2], got 2.5");
  EXPECT_EQ(ErrorOf(R"({"features": {"tau": 0}})"),
            "cfg.json: features.tau: expected a number in (0, 2], got 0");
  EXPECT_EQ(ErrorOf(R"({"throughput": {"slice_trials": -1}})"),
            "cfg.json: throughput.slice_trials: expected an integer in [0, 1000000], got -1");
  EXPECT_EQ(ErrorOf(R"({"trails": 10})"), "cfg.json: trails: unknown key");
  EXPECT_EQ(ErrorOf(R"({"esn": {"stirde": 5}})"), "cfg.json: esn.stirde: unknown key");
  EXPECT_EQ(ErrorOf(R"({"trials": "many"})"),
            "cfg.json: trials: expected an integer, got \"many\"");
  EXPECT_EQ(ErrorOf(R"({"preset": "huge"})"), "preset: expected 'paper' or 'small', got 'huge'");
  EXPECT_NE(ErrorOf("{not json").find("cfg.json: not valid JSON"), std::string::npos);
  EXPECT_EQ(ErrorOf(R"([1, 2])"), "cfg.json: top level: expected a JSON object, got array");
  EXPECT_EQ(ErrorOf(R"({"som": {"arm_grid_search": []}})"),
            "cfg.json: som.arm_grid_search: expected a non-empty array of {rows, cols}");
  EXPECT_EQ(ErrorOf(R"({"prediction": {"contexts": ["ctx-none"]}})"),
            "cfg.json: prediction.contexts: expected one of ctx-no, ctx-act, ctx-dst, ctx-all, "
            "got 'ctx-none'");
  EXPECT_EQ(ErrorOf(R"({"prediction": {"runs": []}})"),
            "cfg.json: prediction.runs: expected a non-empty array of names, got []");
  EXPECT_EQ(ErrorOf(R"({"prediction": {"horizon": 0}})"),
            "cfg.json: prediction.horizon: expected an integer in [1, 50], got 0");
  EXPECT_EQ(ErrorOf(R"({"throughput": {"repetitions": 0}})"),
            "cfg.json: throughput.repetitions: expected an integer in [1, 1000], got 0");
}

TEST(ReproduceConfigTest, MissingFileIsAnError) {
  EXPECT_THROW(LoadReproduceConfig("/nonexistent/cfg.json"), InputError);
}

}  // namespace
}  // namespace nicobench::pipeline
