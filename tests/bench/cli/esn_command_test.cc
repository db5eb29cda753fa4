// Runs `nicobench esn` end to end on a small synthetic dataset and som.h5.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "datasets/dataset_io.h"
#include "datasets/esn_model_file.h"
#include "datasets/schema.h"
#include "datasets/som_file.h"
#include "tests/bench/cli/run_nicobench.h"
#include "tests/core/esn/esn_test_data.h"
#include "tests/datasets/test_directory.h"

namespace nicobench {
namespace {

using nicobench::test::CommandResult;
using nicobench::test::RunNicobench;

class EsnCommandTest : public testing::TempDirTest {
 protected:
  void SetUp() override {
    TempDirTest::SetUp();
    const esn::testing::SyntheticProblem p = esn::testing::MakeSyntheticProblem(70, 5);
    const std::vector<std::string> arm = {"dq_r_shoulder_z", "dq_r_shoulder_y", "dq_r_arm_x",
                                          "dq_r_elbow_y"};
    const std::vector<std::string> hand = {"q_r_thumb_1", "q_r_index_1", "aperture_thumb_index"};
    const int grasp_of_action[7] = {0, 1, 0, 2, 3, 4, 5};
    DatasetMetadata meta;
    meta.seed = 1;
    meta.object_names = {"sphere_small"};
    meta.trials_requested = 70;
    DatasetWriter writer(Path("data.h5"), meta);
    for (const esn::RawTrialSteps& t : p.trials) {
      const int frames = t.steps() * 5 - 2;  // the last step has 3 frames
      RowMatrixXf f = RowMatrixXf::Zero(frames, kColumnCount);
      std::vector<std::int32_t> phases(frames);
      for (int r = 0; r < frames; ++r) {
        const int s = r / 5;
        f(r, 0) = static_cast<float>(t.trial_id);
        f(r, 1) = static_cast<float>(r);
        f(r, 2) = static_cast<float>(r / 60.0);
        f(r, 3) = static_cast<float>(t.action);
        f(r, 4) = static_cast<float>(grasp_of_action[t.action]);
        f(r, 5) = static_cast<float>(t.phase[s]);
        for (int k = 0; k < 4; ++k) f(r, ColumnIndex(arm[k])) = t.arm(k, s);
        for (int k = 0; k < 3; ++k) f(r, ColumnIndex(hand[k])) = t.hand(k, s);
        f(r, ColumnIndex("palm_object_distance")) = t.distance[s];
        f(r, ColumnIndex("object_contact")) = t.contact[s];
        f(r, col::kObjQuat) = 1.0f;  // identity object orientation, so frames can be rendered
        phases[r] = t.phase[s];
      }
      TrialRecord rec;
      rec.index = t.trial_id;
      rec.action = t.action;
      rec.grasp = grasp_of_action[t.action];
      writer.AppendTrial(rec, f, phases);
    }
    writer.Finish();
    std::filesystem::create_directories(Path("som"));
    auto stored = [](const std::string& name, const esn::SomCodebook& s,
                     const std::vector<std::string>& names) {
      // A 1 x K grid holding the codebook; no training windows.
      som::SomConfig config;
      config.rows = 1;
      config.cols = static_cast<int>(s.codebook.cols());
      datasets::StoredSom m{.name = name,
                            .config = config,
                            .map = som::SomMap(config.grid(), s.codebook),
                            .feature_names = names,
                            .zscore_mean = s.mean.cast<double>(),
                            .zscore_std = s.stddev.cast<double>(),
                            .windows = MatrixXf(s.codebook.rows(), 0),
                            .window_trial = {},
                            .window_start = {},
                            .window_phase = {},
                            .window_action = {},
                            .window_grasp = {},
                            .history = {}};
      return m;
    };
    datasets::WriteSomFile(Path("som") / "som.h5",
                           {stored("arm", p.arm, arm), stored("hand", p.hand, hand)});
    std::ofstream(Path("grid.json")) << R"({"seed": 3, "runs": [
        {"name": "A", "units": 40, "spectral_radius": 0.9, "leak": 0.5, "lambda": 1e-4},
        {"name": "B", "units": 20, "spectral_radius": 0.95, "leak": 0.3, "lambda": 1e-6}]})";
  }

  // The inputs every command here shares: the dataset, the maps and the grid.
  std::string CommonInputs() const {
    return " --dataset " + Path("data.h5").string() + " --som " + Path("som").string() +
           " --grid " + Path("grid.json").string();
  }

  // `predict` of run A in one context into pred/ (prefix 3), and the model it wrote.
  datasets::EsnModel PredictRunA(const std::string& context) const {
    const CommandResult run =
        RunNicobench("predict" + CommonInputs() + " --out " + Path("pred").string() +
                     " --runs A --contexts " + context + " --prefix 3");
    EXPECT_EQ(run.exit_code, 0) << run.output;
    return datasets::ReadEsnModel(Path("pred") / "prediction_models" / ("A_" + context + ".h5"));
  }
  // `imagine` of run A's test trial into out/ (prefix 3, 2 panels), and its imagine.json
  // without the timing.
  CommandResult ImagineTrial(int trial, const std::string& out, const std::string& extra) const {
    return RunNicobench("imagine" + CommonInputs() + " --run A --trial " + std::to_string(trial) +
                        " --prefix 3 --panels 2 --out " + Path(out).string() + extra);
  }
  nlohmann::json ImagineJson(const std::string& out) const {
    nlohmann::json j = nlohmann::json::parse(std::ifstream(Path(out) / "imagine.json"));
    j.erase("seconds");
    return j;
  }
};

TEST_F(EsnCommandTest, WritesEsnJsonAndModelsThatReproducePredictions) {
  const CommandResult run = RunNicobench("esn --dataset " + Path("data.h5").string() + " --som " +
                                         Path("som").string() + " --out " + Path("out").string() +
                                         " --grid " + Path("grid.json").string() + " --threads 2");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  std::ifstream in(Path("out") / "esn.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_EQ(j["runs"].size(), 8u);
  EXPECT_EQ(j["train_trials"], 56);
  EXPECT_EQ(j["test_trials"], 14);
  EXPECT_EQ(j["runs"][3]["dims"], 4 + 3 + 9);
  EXPECT_GT(j["runs"][0]["pra"].get<double>(), 0.5);
  EXPECT_FALSE(j["single_trial"].is_null());
  const datasets::EsnModel m =
      datasets::ReadEsnModel(Path("out") / j["runs"][0]["model_file"].get<std::string>());
  EXPECT_EQ(m.run, "A");
  EXPECT_EQ(m.test.size(), 14u);
  std::int64_t steps = 0, correct = 0;
  for (const auto& t : m.test) {
    for (std::size_t s = 0; s < t.truth.size(); ++s) correct += t.truth[s] == t.predicted[s];
    steps += static_cast<std::int64_t>(t.truth.size());
  }
  EXPECT_EQ(steps, j["runs"][0]["test_steps"].get<std::int64_t>());
  EXPECT_DOUBLE_EQ(static_cast<double>(correct) / steps, j["runs"][0]["pra"].get<double>());
}

// predict trains recognition on the same pass: its PRA equals esn's for every run and
// context; the metric table has H rows per method.
TEST_F(EsnCommandTest, PredictWritesMetricsAndMatchesEsnRecognition) {
  const std::string common = " --dataset " + Path("data.h5").string() + " --som " +
                             Path("som").string() + " --grid " + Path("grid.json").string();
  ASSERT_EQ(RunNicobench("esn" + common + " --out " + Path("esn").string() + " --no-models")
                .exit_code,
            0);
  const CommandResult run =
      RunNicobench("predict" + common + " --out " + Path("pred").string() +
                   " --runs A,B --contexts ctx-no,ctx-all --horizon 3 --prefix 4 --threads 2");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json p = nlohmann::json::parse(std::ifstream(Path("pred") / "prediction.json"));
  const nlohmann::json e = nlohmann::json::parse(std::ifstream(Path("esn") / "esn.json"));
  ASSERT_EQ(p["runs"].size(), 4u);
  int matched = 0;
  for (const auto& pr : p["runs"]) {
    EXPECT_EQ(pr["model"].size(), 3u);
    EXPECT_EQ(pr["markov"].size(), 3u);
    EXPECT_GT(pr["imagination"]["trials"].get<int>(), 0);
    for (const auto& er : e["runs"]) {
      if (er["run"] == pr["run"] && er["context"] == pr["context"]) {
        EXPECT_EQ(er["pra"].get<double>(), pr["pra"].get<double>()) << pr["run"];
        ++matched;
      }
    }
  }
  EXPECT_EQ(matched, 4);
  const CommandResult bad = RunNicobench("predict" + common + " --out " + Path("pred").string() +
                                         " --runs Z");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("prediction.runs"), std::string::npos) << bad.output;
}

// --seed keys the split and the reservoirs as reproduce's run seed does: the grid file's
// own seed (3) gives the default run, another seed other reservoirs.
TEST_F(EsnCommandTest, SeedKeysTheSplitAndTheReservoirs) {
  auto esn = [&](const std::string& out, const std::string& seed) {
    const CommandResult r = RunNicobench("esn" + CommonInputs() + " --out " + Path(out).string() +
                                         " --no-models" + seed);
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(std::ifstream(Path(out) / "esn.json"));
  };
  const nlohmann::json plain = esn("e0", ""), three = esn("e3", " --seed 3"),
                       five = esn("e5", " --seed 5");
  EXPECT_EQ(three["grid"]["seed"], 3);
  EXPECT_EQ(five["grid"]["seed"], 5);
  EXPECT_EQ(plain["test_trial_ids"], three["test_trial_ids"]);
  ASSERT_EQ(plain["runs"].size(), five["runs"].size());
  for (std::size_t i = 0; i < plain["runs"].size(); ++i) {
    EXPECT_EQ(plain["runs"][i]["reservoir_seed"], three["runs"][i]["reservoir_seed"]);
    EXPECT_EQ(plain["runs"][i]["pra"], three["runs"][i]["pra"]);
    EXPECT_NE(plain["runs"][i]["reservoir_seed"], five["runs"][i]["reservoir_seed"]);
  }
}

// successor writes one entry per run and context with H horizons of fractions, the same on
// 1 and 2 threads, and names a run the grid does not have.
TEST_F(EsnCommandTest, SuccessorWritesTopOnePerHorizonTheSameOnAnyThreadCount) {
  auto run = [&](const std::string& out, int threads) {
    return RunNicobench("successor" + CommonInputs() + " --out " + Path(out).string() +
                        " --runs A,B --contexts ctx-no,ctx-all --horizon 2 --threads " +
                        std::to_string(threads));
  };
  const CommandResult one = run("s1", 1);
  ASSERT_EQ(one.exit_code, 0) << one.output;
  ASSERT_EQ(run("s2", 2).exit_code, 0);
  nlohmann::json a = nlohmann::json::parse(std::ifstream(Path("s1") / "successor.json"));
  nlohmann::json b = nlohmann::json::parse(std::ifstream(Path("s2") / "successor.json"));
  ASSERT_EQ(a["runs"].size(), 4u);
  for (auto& r : a["runs"]) {
    ASSERT_EQ(r["horizons"].size(), 2u);
    for (const auto& h : r["horizons"]) {
      EXPECT_GT(h["samples"].get<int>(), 0);
      for (const char* key :
           {"arm_top1", "hand_top1", "markov_arm_top1", "persistence_hand_top1"}) {
        EXPECT_GE(h[key].get<double>(), 0.0) << key;
        EXPECT_LE(h[key].get<double>(), 1.0) << key;
      }
    }
    for (const char* key : {"seconds", "seconds_train", "seconds_test"}) r.erase(key);
  }
  for (auto& r : b["runs"]) {
    for (const char* key : {"seconds", "seconds_train", "seconds_test"}) r.erase(key);
  }
  EXPECT_EQ(a["runs"], b["runs"]);
  // Without the state, the readout is the successor table: other figures, same steps.
  ASSERT_EQ(RunNicobench("successor" + CommonInputs() + " --out " + Path("s4").string() +
                         " --runs A,B --contexts ctx-no,ctx-all --horizon 2 --ablate-state")
                .exit_code,
            0);
  const nlohmann::json c = nlohmann::json::parse(std::ifstream(Path("s4") / "successor.json"));
  EXPECT_FALSE(c["state_features"].get<bool>());
  EXPECT_TRUE(a["state_features"].get<bool>());
  int differing = 0;
  for (std::size_t r = 0; r < a["runs"].size(); ++r) {
    for (std::size_t h = 0; h < 2; ++h) {
      const auto& full = a["runs"][r]["horizons"][h];
      const auto& table = c["runs"][r]["horizons"][h];
      EXPECT_EQ(full["samples"], table["samples"]);
      EXPECT_EQ(full["markov_arm_top1"], table["markov_arm_top1"]);
      differing += full["arm_top1"] != table["arm_top1"] || full["hand_top1"] != table["hand_top1"];
    }
  }
  EXPECT_GT(differing, 0);
  const CommandResult bad =
      RunNicobench("successor" + CommonInputs() + " --out " + Path("s3").string() + " --runs Z");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("--runs: expected a run of"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(Path("s3") / "successor.json"));
}

// imagine renders the same PNG bytes twice (skipped without EGL).
TEST_F(EsnCommandTest, ImagineIsDeterministic) {
  const nlohmann::json split_probe = [&] {
    EXPECT_EQ(RunNicobench("esn --dataset " + Path("data.h5").string() + " --som " +
                           Path("som").string() + " --grid " + Path("grid.json").string() +
                           " --out " + Path("esn").string() + " --no-models")
                  .exit_code,
              0);
    return nlohmann::json::parse(std::ifstream(Path("esn") / "esn.json"));
  }();
  const int trial = split_probe["test_trial_ids"][0].get<int>();
  auto imagine = [&](const std::string& out) {
    return RunNicobench("imagine --dataset " + Path("data.h5").string() + " --som " +
                        Path("som").string() + " --grid " + Path("grid.json").string() +
                        " --run A --trial " + std::to_string(trial) + " --prefix 3 --panels 4" +
                        " --out " + Path(out).string());
  };
  const CommandResult a = imagine("im1");
  if (a.exit_code != 0 && a.output.find("EGL") != std::string::npos) {
    GTEST_SKIP() << "EGL unavailable: " << a.output;
  }
  ASSERT_EQ(a.exit_code, 0) << a.output;
  ASSERT_EQ(imagine("im2").exit_code, 0);
  for (const char* name : {"imagine_sheet.png", "imagine_timeline.png"}) {
    auto bytes = [&](const std::string& dir) {
      std::ifstream in(Path(dir) / name, std::ios::binary);
      return std::string(std::istreambuf_iterator<char>(in), {});
    };
    EXPECT_GT(bytes("im1").size(), 1000u) << name;
    EXPECT_EQ(bytes("im1"), bytes("im2")) << name;
  }
}

// imagine with the model `predict` wrote (--esn) gives the imagine.json of the model trained
// in place: same split, normaliser and readouts, loaded bit for bit.
TEST_F(EsnCommandTest, ImagineFromALoadedModelEqualsTrainingInPlace) {
  const datasets::EsnModel m = PredictRunA("ctx-all");
  ASSERT_TRUE(m.prediction.has_value());
  EXPECT_EQ(m.prediction->horizon, 5);
  const int trial = m.test.front().trial_id;
  const CommandResult trained = ImagineTrial(trial, "trained", "");
  if (trained.exit_code != 0 && trained.output.find("EGL") != std::string::npos) {
    GTEST_SKIP() << "EGL unavailable: " << trained.output;
  }
  ASSERT_EQ(trained.exit_code, 0) << trained.output;
  const CommandResult loaded = ImagineTrial(trial, "loaded", " --esn " + Path("pred").string());
  ASSERT_EQ(loaded.exit_code, 0) << loaded.output;
  EXPECT_EQ(ImagineJson("trained").dump(), ImagineJson("loaded").dump());
  const CommandResult missing = ImagineTrial(trial, "x", " --esn " + Path("nowhere").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.output.find("prediction_models/A_ctx-all.h5"), std::string::npos)
      << missing.output;
}

// imagine --seed trains in place as predict --seed does: the same imagination as the model
// predict wrote with that seed; --seed beside --esn is refused.
TEST_F(EsnCommandTest, ImagineWithASeedEqualsTheModelPredictTrainedWithIt) {
  ASSERT_EQ(RunNicobench("predict" + CommonInputs() + " --out " + Path("pred5").string() +
                         " --runs A --contexts ctx-all --prefix 3 --seed 5")
                .exit_code,
            0);
  const datasets::EsnModel m =
      datasets::ReadEsnModel(Path("pred5") / "prediction_models" / "A_ctx-all.h5");
  const int trial = m.test.front().trial_id;
  const CommandResult trained = ImagineTrial(trial, "seeded", " --seed 5");
  if (trained.exit_code != 0 && trained.output.find("EGL") != std::string::npos) {
    GTEST_SKIP() << "EGL unavailable: " << trained.output;
  }
  ASSERT_EQ(trained.exit_code, 0) << trained.output;
  ASSERT_EQ(ImagineTrial(trial, "loaded", " --esn " + Path("pred5").string()).exit_code, 0);
  EXPECT_EQ(ImagineJson("seeded").dump(), ImagineJson("loaded").dump());
  const CommandResult both = ImagineTrial(trial, "x", " --seed 5 --esn " + Path("pred5").string());
  EXPECT_EQ(both.exit_code, 2);
  EXPECT_NE(both.output.find("--seed: expected no --esn"), std::string::npos) << both.output;
}

// Both closed loops run whatever --decoder says; it chooses the one imagine.json's
// "imagined", the sheet and the timeline show.
TEST_F(EsnCommandTest, ImagineDecoderChoosesTheLoopShown) {
  const std::string common = CommonInputs();
  const datasets::EsnModel m = PredictRunA("ctx-no");
  const int trial = m.test.front().trial_id;
  auto imagine = [&](const std::string& decoder) {
    return RunNicobench("imagine" + common + " --esn " + Path("pred").string() +
                        " --run A --context ctx-no --trial " + std::to_string(trial) +
                        " --prefix 3 --panels 2 --decoder " + decoder + " --out " +
                        Path("dec_" + decoder).string());
  };
  const CommandResult nearest = imagine("nearest");
  if (nearest.exit_code != 0 && nearest.output.find("EGL") != std::string::npos) {
    GTEST_SKIP() << "EGL unavailable: " << nearest.output;
  }
  ASSERT_EQ(nearest.exit_code, 0) << nearest.output;
  const CommandResult support = imagine("support");
  ASSERT_EQ(support.exit_code, 0) << support.output;
  auto json_of = [&](const std::string& decoder) {
    return nlohmann::json::parse(std::ifstream(Path("dec_" + decoder) / "imagine.json"));
  };
  const nlohmann::json n = json_of("nearest"), s = json_of("support");
  EXPECT_EQ(n["decoder"], "nearest");
  EXPECT_EQ(s["decoder"], "support");
  EXPECT_EQ(n["decoders"].dump(), s["decoders"].dump());
  for (const auto& [j, name] : {std::pair{n, "nearest"}, std::pair{s, "support"}}) {
    EXPECT_EQ(j["imagined"]["steps_until_wrong"], j["decoders"][name]["steps_until_wrong"]);
    EXPECT_EQ(j["imagined"]["in_order_fraction"], j["decoders"][name]["in_order_fraction"]);
    EXPECT_EQ(j["imagined"]["phase"].size(), j["truth"].size());
  }
  const CommandResult bad = imagine("nearest-neuron");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--decoder"), std::string::npos) << bad.output;
}

TEST_F(EsnCommandTest, BadInputGivesOneClearError) {
  const CommandResult missing =
      RunNicobench("esn --dataset " + Path("nope.h5").string() + " --som " + Path("som").string() +
                   " --out " + Path("out").string() + " --grid " + Path("grid.json").string());
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("nope.h5"), std::string::npos) << missing.output;
  std::ofstream(Path("bad.json")) << R"({"runs": [{"name": "A", "units": 40}]})";
  const CommandResult bad =
      RunNicobench("esn --dataset " + Path("data.h5").string() + " --som " + Path("som").string() +
                   " --out " + Path("out").string() + " --grid " + Path("bad.json").string());
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.output.find("bad.json: runs[0].spectral_radius: missing"), std::string::npos)
      << bad.output;
}

}  // namespace
}  // namespace nicobench
