#include "bench/pipeline/distributed_features.h"

#include <gtest/gtest.h>

#include "core/features/moments.h"

namespace nicobench::pipeline {
namespace {

// A trial table of `trials` trials of varied lengths (a few hundred frames each).
DatasetHeader TrialTable(int trials) {
  DatasetHeader header;
  std::int64_t start = 0;
  for (int t = 0; t < trials; ++t) {
    TrialRecord trial;
    trial.index = t;
    trial.start = start;
    trial.length = 200 + (t * 37) % 250;
    start += trial.length;
    header.trials.push_back(trial);
  }
  header.frame_count = start;
  return header;
}

TEST(DistributedFeaturesTest, RankPlansTileChunksAndTrials) {
  constexpr std::int64_t kChunk = features::kMomentChunkFrames;
  for (int trials : {1, 150, 400, 1000}) {
    const DatasetHeader header = TrialTable(trials);
    for (int size = 1; size <= 6; ++size) {
      std::int64_t next_row = 0, next_trial = 0;
      for (int rank = 0; rank < size; ++rank) {
        const RankRows plan = PlanRankRows(header, rank, size);
        // Rows: consecutive whole chunks (the last one may be short), in rank order.
        EXPECT_EQ(plan.begin, next_row);
        EXPECT_TRUE(plan.begin % kChunk == 0 || plan.begin == header.frame_count);
        EXPECT_TRUE(plan.moments_end % kChunk == 0 || plan.moments_end == header.frame_count);
        next_row = plan.moments_end;
        // Trials: those that start in the rank's rows, read to their end.
        EXPECT_EQ(plan.first_trial, next_trial);
        next_trial = plan.end_trial;
        for (std::int64_t t = plan.first_trial; t < plan.end_trial; ++t) {
          const TrialRecord& trial = header.trials[static_cast<std::size_t>(t)];
          EXPECT_GE(trial.start, plan.begin);
          EXPECT_LT(trial.start, plan.moments_end);
          EXPECT_LE(trial.start + trial.length, plan.read_end);
        }
        EXPECT_GE(plan.read_end, plan.moments_end);
        EXPECT_LE(plan.read_end, header.frame_count);
      }
      EXPECT_EQ(next_row, header.frame_count) << trials << " trials, " << size << " ranks";
      EXPECT_EQ(next_trial, trials);
    }
  }
}

}  // namespace
}  // namespace nicobench::pipeline
