// The parallel generator: 1 and 2 workers give byte-identical /frames, shards merge into
// the unsharded file, and the HDF5 file reads back exactly what the workers produced.
#include "sim/generator/generator.h"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>

#include "core/common/check.h"
#include "datasets/dataset_io.h"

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
