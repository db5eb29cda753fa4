#include "core/esn/phase_evaluation.h"

#include <gtest/gtest.h>

#include "core/common/check.h"

namespace nicobench::esn {
namespace {

TrialPredictions Trial(std::vector<int> truth, std::vector<int> predicted) {
  TrialPredictions t;
  t.truth = std::move(truth);
  t.predicted = std::move(predicted);
  for (std::size_t i = 0; i < t.truth.size(); ++i) t.frame.push_back(25 + 5 * i);
  return t;
}

// Hand-computed: 12 steps, 9 correct; changes 0->1 (delay 1), 1->2 (delay 0),
// 2->0 in trial two (missed), 0->1 in trial two (delay 2).
TEST(PhaseEvaluationTest, HandComputedExample) {
  const std::vector<TrialPredictions> trials = {Trial({0, 0, 1, 1, 1, 2, 2}, {0, 0, 0, 1, 1, 2, 2}),
                                                Trial({2, 0, 1, 1, 1}, {2, 2, 0, 0, 1})};
  const PhaseEvaluation e = EvaluatePhases(trials, 3);
  EXPECT_EQ(e.scored_steps, 12);
  EXPECT_EQ(e.correct_steps, 8);
  EXPECT_DOUBLE_EQ(e.pra, 8.0 / 12.0);
  EXPECT_EQ(e.confusion(0, 0), 2);
  EXPECT_EQ(e.confusion(1, 0), 3);
  EXPECT_EQ(e.confusion(0, 2), 1);
  EXPECT_EQ(e.confusion.sum(), 12);
  EXPECT_DOUBLE_EQ(e.recall[1], 3.0 / 6.0);
  EXPECT_EQ(e.total_changes, 4);
  EXPECT_EQ(e.total_recognised, 3);
  EXPECT_EQ(e.changes[1], 2);
  EXPECT_DOUBLE_EQ(e.mean_delay[1], 1.5);
  EXPECT_DOUBLE_EQ(e.mean_delay[2], 0.0);
  EXPECT_EQ(e.mean_delay[0], -1.0);  // the change to 0 was missed
  EXPECT_DOUBLE_EQ(e.overall_mean_delay, 1.0);
  EXPECT_EQ(e.delay_histogram, (std::vector<std::int64_t>{1, 1, 1}));
  EXPECT_DOUBLE_EQ(TrialAccuracy(trials[0]), 6.0 / 7.0);
}

TEST(PhaseEvaluationTest, RejectsBadInput) {
  EXPECT_THROW(EvaluatePhases({Trial({0, 1}, {0})}, 3), InputError);
  EXPECT_THROW(EvaluatePhases({Trial({0, 3}, {0, 0})}, 3), InputError);
  const PhaseEvaluation empty = EvaluatePhases({}, 27);
  EXPECT_EQ(empty.pra, 0.0);
  EXPECT_EQ(empty.recall[5], -1.0);
}

}  // namespace
}  // namespace nicobench::esn
