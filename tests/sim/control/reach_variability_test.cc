// Reach variability: draws keyed by the trial and within their documented bounds; off
// changes nothing; a bowed segment deviates sideways by ratio x chord at mid-path and
// keeps both ends.
#include "sim/control/reach_variability.h"

#include <gtest/gtest.h>

#include <cmath>

namespace nicobench::sim {
namespace {

TEST(ReachVariabilityTest, DrawsAreKeyedByTheTrialAndBounded) {
  const ReachVariabilityOptions options;
  const ReachVariation a = DrawReachVariation(options, 9, 4);
  const ReachVariation b = DrawReachVariation(options, 9, 4);
  EXPECT_EQ(a.bow_ratio, b.bow_ratio);
  EXPECT_EQ(a.duration_factor, b.duration_factor);
  EXPECT_EQ(a.swivel_rad, b.swivel_rad);
  EXPECT_NE(a.duration_factor, DrawReachVariation(options, 9, 5).duration_factor);
  EXPECT_NE(a.duration_factor, DrawReachVariation(options, 10, 4).duration_factor);
  double sum = 0.0, sum2 = 0.0;
  const int n = 4000;
  for (int t = 0; t < n; ++t) {
    const ReachVariation v = DrawReachVariation(options, 1, t);
    for (double r : v.bow_ratio) EXPECT_LE(std::abs(r), options.bow_ratio_max);
    EXPECT_LE(std::abs(v.duration_factor - 1.0), 2.0 * options.duration_cv + 1e-12);
    EXPECT_LE(std::abs(v.swivel_rad), 2.5 * options.swivel_sd_rad + 1e-12);
    sum += v.duration_factor;
    sum2 += v.duration_factor * v.duration_factor;
  }
  const double mean = sum / n;
  const double sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_NEAR(mean, 1.0, 0.01);
  // Clipping at 2 sd leaves about 0.88 of the standard deviation.
  EXPECT_NEAR(sd, 0.88 * options.duration_cv, 0.1 * options.duration_cv);
}

TEST(ReachVariabilityTest, DisabledDrawsAreNeutral) {
  ReachVariabilityOptions off;
  off.enabled = false;
  const ReachVariation v = DrawReachVariation(off, 9, 4);
  for (double r : v.bow_ratio) EXPECT_EQ(r, 0.0);
  EXPECT_EQ(v.duration_factor, 1.0);
  EXPECT_EQ(v.swivel_rad, 0.0);
}

TEST(ReachVariabilityTest, BowedSegmentDeviatesSidewaysAndKeepsItsEnds) {
  ActionScript script;
  PhaseSpec reach;
  reach.label = Phase::kMoveToPoint;
  reach.arm.mode = ArmGoal::Mode::kAbsolute;
  reach.arm.pose.translation() = Eigen::Vector3d(0.3, 0.0, 0.0);
  reach.arm.duration = 1.0;
  reach.hold = 0.1;
  reach.timeout = 3.0;
  script.phases.push_back(reach);
  ReachVariation v;
  v.bow_ratio[0] = 0.05;
  v.duration_factor = 1.1;
  ApplyReachVariation(v, &script);
  const PhaseSpec& p = script.phases[0];
  EXPECT_DOUBLE_EQ(p.arm.duration, 1.1);
  EXPECT_DOUBLE_EQ(p.hold, 0.1 * 1.1);
  EXPECT_DOUBLE_EQ(p.timeout, 3.0 * 1.1);
  EXPECT_EQ(p.arm.lateral_bow_ratio, 0.05);

  ActionRunner runner(script, Eigen::Isometry3d::Identity(), Synergy{});
  const Eigen::Vector3d mid = runner.CommandAt(0.55).X_WT.translation();
  // Chord along +x: the bow is along z x x = +y, 0.05 x 0.3 m at mid-path.
  EXPECT_NEAR(mid.x(), 0.15, 1e-9);
  EXPECT_NEAR(mid.y(), 0.05 * 0.3, 1e-9);
  EXPECT_NEAR(mid.z(), 0.0, 1e-12);
  EXPECT_NEAR(runner.CommandAt(0.0).X_WT.translation().norm(), 0.0, 1e-12);
  EXPECT_NEAR((runner.CommandAt(1.1).X_WT.translation() - Eigen::Vector3d(0.3, 0, 0)).norm(), 0.0,
              1e-12);
}

TEST(ReachVariabilityTest, WithAViaPointOnlyTheTransportBowsAndTheApproachIsStraight) {
  ActionScript script;
  PhaseSpec reach;
  reach.label = Phase::kMoveToGrasp;
  reach.arm.mode = ArmGoal::Mode::kAbsolute;
  reach.arm.pose.translation() = Eigen::Vector3d(0.3, 0.0, -0.05);
  reach.arm.has_via = true;
  reach.arm.via.translation() = Eigen::Vector3d(0.3, 0.0, 0.0);
  reach.arm.via_fraction = 0.6;
  reach.arm.duration = 1.0;
  reach.arm.lateral_bow_ratio = 0.05;
  script.phases.push_back(reach);
  ActionRunner runner(script, Eigen::Isometry3d::Identity(), Synergy{});
  // Transport: the bow peaks half way to the via point, 0.05 x 0.3 m sideways.
  EXPECT_NEAR(runner.CommandAt(0.3).X_WT.translation().y(), 0.05 * 0.3, 1e-9);
  EXPECT_NEAR(runner.CommandAt(0.6).X_WT.translation().y(), 0.0, 1e-12);
  // Approach: on the line from the via point to the goal.
  for (double t : {0.7, 0.8, 0.9, 1.0}) {
    const Eigen::Vector3d p = runner.CommandAt(t).X_WT.translation();
    EXPECT_NEAR(p.x(), 0.3, 1e-12) << t;
    EXPECT_NEAR(p.y(), 0.0, 1e-12) << t;
  }
}

}  // namespace
}  // namespace nicobench::sim
