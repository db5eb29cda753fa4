// Scoring of online phase predictions: phase recognition accuracy (PRA, the share of
// post-warm-up test steps whose predicted phase equals the ground truth), the per-phase
// confusion matrix, and the delay with which phase changes are recognised.
//
// Delay: for every ground-truth phase change inside the scored steps of a trial (step s
// with truth[s] != truth[s - 1], s >= 1 in scored-step indexing), the delay is the number
// of steps from s until the prediction first equals the new phase, searched up to the next
// change; if it never does within that segment, the change counts as missed.
#pragma once

#include <cstdint>
#include <vector>

#include "core/common/eigen_types.h"

namespace nicobench::esn {

// Scored (post-warm-up) steps of one trial.
struct TrialPredictions {
  int trial_id = 0;
  std::vector<int> frame;      // frame index within the trial of each scored step
  std::vector<int> truth;      // ground-truth phase
  std::vector<int> predicted;  // predicted phase
};

struct PhaseEvaluation {
  int classes = 0;
  std::int64_t scored_steps = 0;
  std::int64_t correct_steps = 0;
  double pra = 0.0;  // correct / scored, in [0, 1] (0 when nothing was scored)
  // confusion(true, predicted) counts, [classes x classes].
  Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic> confusion;
  std::vector<double> recall;  // per true phase; -1 where the phase never occurs
  // Per new phase of a change: changes seen, changes recognised, mean delay [steps] over
  // the recognised ones (-1 if none).
  std::vector<std::int64_t> changes;
  std::vector<std::int64_t> recognised;
  std::vector<double> mean_delay;
  std::int64_t total_changes = 0;
  std::int64_t total_recognised = 0;
  double overall_mean_delay = -1.0;  // over all recognised changes
  // delay_histogram[d] = recognised changes with delay d (d = 0 .. max seen).
  std::vector<std::int64_t> delay_histogram;
};

// @throws InputError if a trial's arrays differ in length or a label is outside
// [0, classes).
PhaseEvaluation EvaluatePhases(const std::vector<TrialPredictions>& trials, int classes);

// Share of a trial's scored steps predicted correctly (0 for an empty trial).
double TrialAccuracy(const TrialPredictions& trial);

}  // namespace nicobench::esn
