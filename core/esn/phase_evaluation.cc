#include "core/esn/phase_evaluation.h"

#include "core/common/check.h"

namespace nicobench::esn {

PhaseEvaluation EvaluatePhases(const std::vector<TrialPredictions>& trials, int classes) {
  NB_DEMAND(classes >= 1);
  PhaseEvaluation e;
  e.classes = classes;
  e.confusion.setZero(classes, classes);
  e.changes.assign(classes, 0);
  e.recognised.assign(classes, 0);
  std::vector<double> delay_sum(classes, 0.0);
  double all_delay_sum = 0.0;
  for (const TrialPredictions& trial : trials) {
    const std::size_t steps = trial.truth.size();
    NB_THROW_UNLESS(trial.predicted.size() == steps && trial.frame.size() == steps,
                    "trial " << trial.trial_id << ": expected equal numbers of frames, true and "
                             << "predicted phases, got " << trial.frame.size() << ", " << steps
                             << ", " << trial.predicted.size());
    for (std::size_t s = 0; s < steps; ++s) {
      const int t = trial.truth[s];
      const int p = trial.predicted[s];
      NB_THROW_UNLESS(t >= 0 && t < classes && p >= 0 && p < classes,
                      "trial " << trial.trial_id << ": phase: expected 0.." << classes - 1
                               << ", got true " << t << ", predicted " << p);
      ++e.confusion(t, p);
      if (t == p) ++e.correct_steps;
    }
    e.scored_steps += static_cast<std::int64_t>(steps);
    // Phase changes and their recognition delay, segment by segment.
    for (std::size_t s = 1; s < steps; ++s) {
      if (trial.truth[s] == trial.truth[s - 1]) continue;
      const int phase = trial.truth[s];
      ++e.changes[phase];
      ++e.total_changes;
      for (std::size_t r = s; r < steps && trial.truth[r] == phase; ++r) {
        if (trial.predicted[r] != phase) continue;
        const std::size_t delay = r - s;
        ++e.recognised[phase];
        ++e.total_recognised;
        delay_sum[phase] += static_cast<double>(delay);
        all_delay_sum += static_cast<double>(delay);
        if (e.delay_histogram.size() <= delay) e.delay_histogram.resize(delay + 1, 0);
        ++e.delay_histogram[delay];
        break;
      }
    }
  }
  e.pra = e.scored_steps > 0 ? static_cast<double>(e.correct_steps) / e.scored_steps : 0.0;
  e.recall.assign(classes, -1.0);
  e.mean_delay.assign(classes, -1.0);
  for (int c = 0; c < classes; ++c) {
    const std::int64_t row = e.confusion.row(c).sum();
    if (row > 0) e.recall[c] = static_cast<double>(e.confusion(c, c)) / row;
    if (e.recognised[c] > 0) e.mean_delay[c] = delay_sum[c] / e.recognised[c];
  }
  if (e.total_recognised > 0) e.overall_mean_delay = all_delay_sum / e.total_recognised;
  return e;
}

double TrialAccuracy(const TrialPredictions& trial) {
  if (trial.truth.empty()) return 0.0;
  std::size_t correct = 0;
  for (std::size_t s = 0; s < trial.truth.size(); ++s) {
    if (trial.truth[s] == trial.predicted[s]) ++correct;
  }
  return static_cast<double>(correct) / trial.truth.size();
}

}  // namespace nicobench::esn
