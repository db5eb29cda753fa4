// Synthetic, paper-sized inputs for the figure tests (deterministic, from nicobench::Rng).
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "bench/report/figures_dendrogram.h"
#include "bench/report/figures_som.h"
#include "bench/report/figures_timeline.h"
#include "core/common/random.h"

namespace nicobench::report::testing {

inline const std::vector<std::string>& PhaseNames() {
  static const std::vector<std::string> names = {
      "preshape",    "move-to-grasp", "closing",       "lift",           "pick-hold",
      "pick-return", "move-to-eat",   "eat-hold",      "open-after-eat", "transport",
      "lower",       "release",       "place-retract", "move-to-push",   "push-contact",
      "push",        "push-retract",  "move-to-tap",   "tap-down",       "tap-up",
      "tap-retract", "move-to-point", "point-hold",    "point-retract",  "raise-arm",
      "wave",        "lower-arm"};
  return names;
}

inline const std::vector<std::string>& GraspNames() {
  static const std::vector<std::string> names = {"power", "precision", "push",
                                                 "tap",   "point",     "wave"};
  return names;
}

// Complete-linkage clustering of n points on a line: a valid, monotone SciPy-layout Z.
inline MatrixXd SyntheticLinkage(int n, std::uint64_t seed) {
  Rng rng(seed, 7);
  std::vector<double> x(n);
  for (double& v : x) v = rng.Uniform();
  std::vector<std::vector<int>> members(n);
  std::vector<int> ids(n);
  for (int i = 0; i < n; ++i) {
    members[i] = {i};
    ids[i] = i;
  }
  MatrixXd z(n - 1, 4);
  for (int step = 0; step < n - 1; ++step) {
    double best = INFINITY;
    int bi = 0, bj = 1;
    for (std::size_t i = 0; i < members.size(); ++i) {
      for (std::size_t j = i + 1; j < members.size(); ++j) {
        double d = 0.0;
        for (int a : members[i]) {
          for (int b : members[j]) d = std::max(d, std::abs(x[a] - x[b]));
        }
        if (d < best) {
          best = d;
          bi = static_cast<int>(i);
          bj = static_cast<int>(j);
        }
      }
    }
    members[bi].insert(members[bi].end(), members[bj].begin(), members[bj].end());
    z.row(step) << std::min(ids[bi], ids[bj]), std::max(ids[bi], ids[bj]), best * 1.6,
        static_cast<double>(members[bi].size());
    ids[bi] = n + step;
    members.erase(members.begin() + bj);
    ids.erase(ids.begin() + bj);
  }
  return z;
}

// A map whose dominant label varies smoothly over the grid, with dead neurons at the rim.
inline SomLabelMapFigure SyntheticLabelMap(int rows, int cols, int labels, bool with_purity) {
  SomLabelMapFigure figure;
  figure.rows = rows;
  figure.cols = cols;
  Rng rng(3, 11);
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      const bool rim = r == 0 || c == 0 || r == rows - 1 || c == cols - 1;
      const bool dead = rim && rng.Uniform() < 0.4;
      const int label = (r * 3 / rows) * ((labels + 2) / 3) + c * ((labels + 2) / 3) / cols;
      figure.labels.push_back(dead ? -1 : std::min(label, labels - 1));
      if (with_purity) figure.purity.push_back(dead ? 0.0 : 0.4 + 0.6 * rng.Uniform());
    }
  }
  return figure;
}

inline BmuTrajectoryFigure SyntheticTrajectory(int steps) {
  BmuTrajectoryFigure figure;
  figure.rows = 35;
  figure.cols = 35;
  figure.phase_names = PhaseNames();
  const std::vector<int> eat = {0, 1, 2, 6, 7, 8};
  for (int t = 0; t < steps; ++t) {
    const int row = static_cast<int>(17 + 10 * std::sin(t * 0.09));
    const int col = std::min(34, t * 34 / std::max(1, steps - 1));
    figure.bmu.push_back({row, col});
    figure.phase.push_back(eat[std::min<std::size_t>(eat.size() - 1, t * eat.size() / steps)]);
  }
  figure.first_step = 5;
  return figure;
}

inline PhaseTimelineFigure SyntheticTimeline(int steps) {
  PhaseTimelineFigure figure;
  figure.phase_names = PhaseNames();
  const std::vector<int> eat = {0, 1, 2, 6, 7, 8};
  Rng rng(5, 1);
  std::vector<int> no, all;
  figure.arm_distribution = MatrixXd::Zero(steps, 27);
  figure.hand_distribution = MatrixXd::Zero(steps, 27);
  for (int t = 0; t < steps; ++t) {
    const int truth = eat[std::min<std::size_t>(eat.size() - 1, t * eat.size() / steps)];
    figure.ground_truth.push_back(truth);
    all.push_back(truth);
    no.push_back(t == 13 ? 0 : truth);
    for (int k : eat) {
      figure.arm_distribution(t, k) = (k == truth ? 6.0 : 0.0) + 3.0 * rng.Uniform();
      figure.hand_distribution(t, k) = (k == truth ? 9.0 : 0.0) + 1.0 * rng.Uniform();
    }
  }
  figure.predictions = {{"ctx-no", no}, {"ctx-all", all}};
  figure.first_step = 5;
  figure.title = "Eat trial 17";
  return figure;
}

}  // namespace nicobench::report::testing
