// The parallel generator: 1 and 2 workers give byte-identical /frames, shards merge into
// the unsharded file, and the HDF5 file reads back exactly what the workers produced.
#include "sim/generator/generator.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <numeric>

#include "core/common/check.h"
#include "datasets/dataset_io.h"
#include "sim/generator/simulator_options.h"

namespace nicobench::sim {
namespace {

std::filesystem::path TempPath(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("nicobench_generator_test_" + std::to_string(::getpid()) + "_" + name);
}

GenerateOptions SmallRun(int workers) {
  GenerateOptions options;
  options.trials = 9;
  options.seed = 77;
  options.workers = workers;
  options.progress = false;
  return options;
}

void ExpectSameData(const Dataset& a, const Dataset& b) {
  ASSERT_EQ(a.frames.rows(), b.frames.rows());
  ASSERT_EQ(a.frames.cols(), b.frames.cols());
  EXPECT_EQ(0, std::memcmp(a.frames.data(), b.frames.data(), a.frames.size() * sizeof(float)));
  EXPECT_EQ(a.phases, b.phases);
  ASSERT_EQ(a.header.trials.size(), b.header.trials.size());
  for (std::size_t i = 0; i < a.header.trials.size(); ++i) {
    EXPECT_EQ(a.header.trials[i], b.header.trials[i]) << i;
  }
}

TEST(GeneratorTest, OneAndTwoWorkersGiveIdenticalBytes) {
  const auto one = TempPath("w1.h5");
  const auto two = TempPath("w2.h5");
  const GenerationStats s1 = GenerateDataset(DefaultRobotModel(), SmallRun(1), one);
  const GenerationStats s2 = GenerateDataset(DefaultRobotModel(), SmallRun(2), two);
  EXPECT_EQ(s1.trials, 9);
  EXPECT_EQ(s2.workers, 2);
  EXPECT_EQ(s1.frames, s2.frames);
  EXPECT_EQ(s1.retries, s2.retries);
  const Dataset a = ReadDataset(one);
  const Dataset b = ReadDataset(two);
  ExpectSameData(a, b);
  EXPECT_EQ(a.header.trial_count(), 9);
  EXPECT_EQ(a.header.object_names.size(), 14u);
  EXPECT_NE(a.header.generation_stats.find("\"retries\""), std::string::npos);
  std::filesystem::remove(one);
  std::filesystem::remove(two);
}

// With pinch_spin (on by default) a precision grasp of the dumbbell plans a chosen spin
// and holds it on the approach: one and two workers still give the same bytes (seed 77's
// first such trial and the one before it).
TEST(GeneratorTest, OneAndTwoWorkersAgreeWithAChosenSpin) {
  GenerateOptions options = SmallRun(1);
  std::int64_t dumbbell = -1;
  for (std::int64_t t = 1; dumbbell < 0 && t < 400; ++t) {
    TrialPlan plan;
    AssignTrial(options.seed, t, AllObjects(), plan);
    if (plan.object == ObjectIndex("irregular_dumbbell") && plan.grasp == GraspKind::kPrecision)
      dumbbell = t;
  }
  ASSERT_GT(dumbbell, 0);
  ASSERT_TRUE(options.runner.simulator.pinch_spin.enabled);
  std::vector<float> frames[2];
  for (int workers : {1, 2}) {
    options.workers = workers;
    GenerateTrials(DefaultRobotModel(), options, dumbbell - 1, dumbbell + 1, [&](TrialResult&& r) {
      auto& f = frames[workers - 1];
      f.insert(f.end(), r.frames.begin(), r.frames.end());
    });
  }
  ASSERT_GT(frames[0].size(), 0u);
  ASSERT_EQ(frames[0].size(), frames[1].size());
  EXPECT_EQ(0, std::memcmp(frames[0].data(), frames[1].data(), frames[0].size() * sizeof(float)));
}

TEST(GeneratorTest, FileHoldsExactlyWhatTheWorkersProduced) {
  const auto path = TempPath("roundtrip.h5");
  GenerateOptions options = SmallRun(2);
  options.trials = 5;
  std::vector<TrialResult> produced;
  GenerateTrials(DefaultRobotModel(), options, 0, 5,
                 [&produced](TrialResult&& r) { produced.push_back(std::move(r)); });
  ASSERT_EQ(produced.size(), 5u);
  for (std::size_t i = 0; i < produced.size(); ++i)
    EXPECT_EQ(produced[i].plan.trial, static_cast<std::int64_t>(i));
  GenerateDataset(DefaultRobotModel(), options, path);
  const Dataset data = ReadDataset(path);
  std::int64_t row = 0;
  for (const TrialResult& r : produced) {
    const TrialRecord& record = data.header.trials[static_cast<std::size_t>(r.plan.trial)];
    EXPECT_EQ(record.start, row);
    EXPECT_EQ(record.length, r.length());
    EXPECT_EQ(record.action, static_cast<int>(r.plan.action));
    EXPECT_EQ(record.object, r.plan.object);
    EXPECT_EQ(record.grasp, static_cast<int>(r.plan.grasp));
    EXPECT_EQ(record.seed, r.plan.trial_seed);
    EXPECT_EQ(0, std::memcmp(data.frames.row(row).data(), r.frames.data(),
                             r.frames.size() * sizeof(float)));
    for (std::int64_t f = 0; f < r.length(); ++f) EXPECT_EQ(data.phases[row + f], r.phases[f]);
    row += r.length();
  }
  EXPECT_EQ(row, data.frames.rows());
  std::filesystem::remove(path);
}

TEST(GeneratorTest, ShardsMergeIntoTheUnshardedFile) {
  const auto whole = TempPath("whole.h5");
  GenerateOptions options = SmallRun(1);
  options.trials = 6;
  GenerateDataset(DefaultRobotModel(), options, whole);
  std::vector<std::filesystem::path> shards;
  for (int i = 0; i < 3; ++i) {
    GenerateOptions shard = options;
    shard.shard = ShardSpec{i, 3};
    shards.push_back(TempPath("shard" + std::to_string(i) + ".h5"));
    GenerateDataset(DefaultRobotModel(), shard, shards.back());
  }
  const auto merged = TempPath("merged.h5");
  MergeDatasets({shards[2], shards[0], shards[1]}, merged);
  ExpectSameData(ReadDataset(whole), ReadDataset(merged));
  for (const auto& p : shards) std::filesystem::remove(p);
  std::filesystem::remove(whole);
  std::filesystem::remove(merged);
}

// FNV-1a over bytes: a fingerprint of generated data.
std::uint64_t Fnv1a(const void* data, std::size_t size) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (std::size_t i = 0; i < size; ++i) h = (h ^ p[i]) * 0x100000001b3ull;
  return h;
}

TEST(GeneratorTest, EveryMechanismOffGivesTheOriginalSimulatorsFrames) {
  // The fingerprint of seed 77, trials 0..6, of the simulator before its mechanism
  // switches existed: all switched off must reproduce it bit for bit (recorded with the
  // build's -ffp-contract=off; the commit that set it says how it was carried over).
  GenerateOptions options = SmallRun(2);
  options.trials = 7;
  options.runner.simulator = AllMechanismsOff();
  std::vector<float> frames;
  std::vector<std::int32_t> phases;
  GenerateTrials(DefaultRobotModel(), options, 0, 7, [&](TrialResult&& r) {
    frames.insert(frames.end(), r.frames.begin(), r.frames.end());
    phases.insert(phases.end(), r.phases.begin(), r.phases.end());
  });
  EXPECT_EQ(phases.size(), 2104u);
  EXPECT_EQ(Fnv1a(phases.data(), phases.size() * sizeof(std::int32_t)), 0x43b07026325b4fe2ull);
  if (!NICOBENCH_FINGERPRINT_BUILD) {
    GTEST_SKIP() << "the frames' fingerprint was recorded by GCC with -march=x86-64-v3; "
                    "this build's floating point differs in the last bits";
  }
  EXPECT_EQ(Fnv1a(frames.data(), frames.size() * sizeof(float)), 0xdb08e336879a57faull);
}

TEST(GeneratorTest, SimulatorOptionsAreRecordedInTheFile) {
  const auto path = TempPath("options.h5");
  GenerateOptions options = SmallRun(1);
  options.trials = 2;
  options.runner.simulator.reach_variability.enabled = false;
  options.runner.simulator.synergy_timing.jitter = 0.02;
  GenerateDataset(DefaultRobotModel(), options, path);
  const DatasetHeader header = ReadDatasetHeader(path);
  EXPECT_EQ(SimulatorOptionsFromJson(nlohmann::json::parse(header.simulator_options), "file"),
            options.runner.simulator);
  std::filesystem::remove(path);
}

TEST(GeneratorTest, ReachableSamplingLowersRetries) {
  GenerateOptions options = SmallRun(2);
  options.trials = 21;
  GenerationStats with_sampling, without;
  with_sampling = GenerateTrials(DefaultRobotModel(), options, 0, 21, [](TrialResult&&) {});
  options.runner.simulator.reachable_sampling.enabled = false;
  without = GenerateTrials(DefaultRobotModel(), options, 0, 21, [](TrialResult&&) {});
  const auto unreachable = static_cast<int>(FailureCause::kTargetUnreachable);
  EXPECT_LT(with_sampling.retries[unreachable], without.retries[unreachable]);
  EXPECT_LT(with_sampling.total_retries(), without.total_retries());
  EXPECT_GT(with_sampling.pose_resamples, 0);
  EXPECT_EQ(without.pose_resamples, 0);
  // Every failed attempt is counted once in the phase it failed in.
  for (const GenerationStats* stats : {&with_sampling, &without}) {
    for (int c = 0; c < kFailureCauseCount; ++c) {
      const auto& by_phase = stats->retry_phases[static_cast<std::size_t>(c)];
      EXPECT_EQ(std::accumulate(by_phase.begin(), by_phase.end(), std::int64_t{0}),
                stats->retries[static_cast<std::size_t>(c)])
          << FailureCauseName(static_cast<FailureCause>(c));
    }
  }
  const nlohmann::json json = nlohmann::json::parse(without.ToJson());
  std::int64_t unreachable_listed = 0;
  for (const auto& [phase, n] : json["retry_phases"]["target_unreachable"].items()) {
    unreachable_listed += n.get<std::int64_t>();
  }
  EXPECT_EQ(unreachable_listed, without.retries[unreachable]);
}

TEST(GeneratorTest, ShardRangesTileTheRun) {
  std::int64_t next = 0;
  for (int i = 0; i < 7; ++i) {
    const auto [b, e] = ShardRange(4200, ShardSpec{i, 7});
    EXPECT_EQ(b, next);
    EXPECT_EQ(e - b, 600);
    next = e;
  }
  EXPECT_EQ(next, 4200);
  EXPECT_THROW(ShardRange(10, ShardSpec{3, 3}), InputError);
  EXPECT_THROW(ShardRange(2, ShardSpec{0, 3}), InputError);
}

TEST(GeneratorTest, BadOptionsAreInputErrors) {
  GenerateOptions options = SmallRun(1);
  options.trials = 0;
  EXPECT_THROW(GenerateDataset(DefaultRobotModel(), options, TempPath("never.h5")), InputError);
  options.trials = 3;
  options.workers = 0;
  EXPECT_THROW(GenerateDataset(DefaultRobotModel(), options, TempPath("never.h5")), InputError);
  EXPECT_FALSE(std::filesystem::exists(TempPath("never.h5")));
}

}  // namespace
}  // namespace nicobench::sim
