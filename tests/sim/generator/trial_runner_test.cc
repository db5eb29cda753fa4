// Trials in the real ODE World: every action runs its phase sequence in order and ends in
// its final phase; one trial per object generates end to end; the logged rows carry the
// trial's labels.
#include "sim/generator/trial_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <utility>

#include "datasets/schema.h"
#include "sim/world/objects.h"

namespace nicobench::sim {
namespace {

// The distinct phases of a trial, in order of appearance.
std::vector<Phase> PhaseRuns(const std::vector<std::int32_t>& phases) {
  std::vector<Phase> runs;
  for (std::int32_t p : phases) {
    if (runs.empty() || static_cast<int>(runs.back()) != p) runs.push_back(static_cast<Phase>(p));
  }
  return runs;
}

void ExpectConsistentTrial(const TrialResult& result) {
  const std::string where = "trial " + std::to_string(result.plan.trial) + " (" +
                            std::string(ActionName(result.plan.action)) + ", " +
                            AllObjects()[result.plan.object].name + ")";
  ASSERT_GT(result.length(), 0) << where;
  ASSERT_EQ(result.frames.size(), static_cast<std::size_t>(result.length() * kColumnCount));
  EXPECT_EQ(PhaseRuns(result.phases), PhaseSequence(result.plan.action)) << where;
  for (std::int64_t f = 0; f < result.length(); ++f) {
    const float* row = &result.frames[static_cast<std::size_t>(f * kColumnCount)];
    ASSERT_EQ(row[col::kTrial], static_cast<float>(result.plan.trial));
    ASSERT_EQ(row[col::kFrame], static_cast<float>(f));
    ASSERT_FLOAT_EQ(row[col::kTime], static_cast<float>(f / 60.0));
    ASSERT_EQ(row[col::kAction], static_cast<float>(result.plan.action));
    ASSERT_EQ(row[col::kGrasp], static_cast<float>(result.plan.grasp));
    ASSERT_EQ(row[col::kPhase], static_cast<float>(result.phases[f]));
    for (int c = 0; c < kColumnCount; ++c) ASSERT_TRUE(std::isfinite(row[c])) << where << " " << c;
  }
}

TEST(TrialRunnerTest, EveryActionRunsItsSequenceOnSeveralSeeds) {
  TrialRunner runner(DefaultRobotModel(), TrialRunnerOptions{});
  for (std::uint64_t seed : {1ull, 2ull, 3ull}) {
    for (std::int64_t trial = 0; trial < kActionCount; ++trial) {
      const TrialResult result = runner.Run(seed, trial);
      EXPECT_EQ(static_cast<int>(result.plan.action), trial);
      ExpectConsistentTrial(result);
      // Frame 0 is the first frame of preshape.
      EXPECT_EQ(result.phases.front(), static_cast<int>(Phase::kPreshape));
    }
  }
}

TEST(TrialRunnerTest, OneTrialPerObjectEndToEnd) {
  TrialRunner runner(DefaultRobotModel(), TrialRunnerOptions{});
  const std::uint64_t seed = 11;
  std::set<int> done;
  for (std::int64_t trial = 0; done.size() < AllObjects().size() && trial < 400; ++trial) {
    TrialPlan plan;
    AssignTrial(seed, trial, AllObjects(), plan);
    if (done.count(plan.object)) continue;
    const TrialResult result = runner.Run(seed, trial);
    EXPECT_EQ(result.plan.object, plan.object);
    ExpectConsistentTrial(result);
    const float size = result.frames[col::kObjectSize];
    EXPECT_FLOAT_EQ(size, static_cast<float>(AllObjects()[plan.object].bounding_radius_m));
    done.insert(plan.object);
  }
  EXPECT_EQ(done.size(), AllObjects().size());
}

TEST(TrialRunnerTest, SameTrialTwiceGivesIdenticalBytes) {
  TrialRunner a(DefaultRobotModel(), TrialRunnerOptions{});
  const TrialResult first = a.Run(5, 2);
  const TrialResult other = a.Run(5, 3);  // something else in between
  const TrialResult again = a.Run(5, 2);
  ASSERT_EQ(first.frames.size(), again.frames.size());
  EXPECT_EQ(0, std::memcmp(first.frames.data(), again.frames.data(), first.frames.size() * 4));
  EXPECT_EQ(first.phases, again.phases);
  EXPECT_NE(first.frames.size(), 0u);
  EXPECT_GT(other.length(), 0);
}

TEST(TrialRunnerTest, GraspingActionsCarryTheObject) {
  TrialRunner runner(DefaultRobotModel(), TrialRunnerOptions{});
  for (std::int64_t trial : {0, 7, 14}) {  // picks
    const TrialResult result = runner.Run(21, trial);
    ASSERT_EQ(result.plan.action, ActionKind::kPick);
    // During pick-hold the object is above its resting height and touches the hand.
    const double rest_z = result.frames[col::kObjPos + 2];  // frame 0: resting on the table
    bool lifted = false;
    for (std::int64_t f = 0; f < result.length(); ++f) {
      if (result.phases[f] != static_cast<int>(Phase::kPickHold)) continue;
      const float* row = &result.frames[static_cast<std::size_t>(f * kColumnCount)];
      EXPECT_EQ(row[col::kObjectContact], 1.0f);
      lifted = lifted || row[col::kObjPos + 2] > rest_z + 0.05;
    }
    EXPECT_TRUE(lifted) << "trial " << trial;
  }
}

// A precision pick of the small disc and of the dumbbell, end to end in the World: the
// closing ends on a pinch (thumb and index both on the object), and the trial lifts it.
// With pinch_aim off, three of these six attempts time out in the closing (the disc's
// first, the dumbbell's second and third); about 1 in 12 precision pinches of the small
// disc still does with it on (sim/README.md), so the trials are fixed, not sampled.
TEST(TrialRunnerTest, PrecisionPinchesTheDiscAndTheDumbbell) {
  TrialRunnerOptions options;
  options.simulator.pinch_aim.enabled = true;  // off by default (simulator_options.h)
  // pinch_aim's own behaviour: with its extended fingers every spin clears, and pinch_spin
  // would turn the palm to the clearest one, which the dumbbell's trial 0 does not survive
  // (the two together are not the default).
  options.simulator.pinch_spin.enabled = false;
  TrialRunner runner(DefaultRobotModel(), options);
  for (const char* name : {"disc_small", "irregular_dumbbell"}) {
    for (std::int64_t trial : {0, 1, 2}) {
      TrialPlan plan = PlanTrial(5, trial, 0, AllObjects(), runner.region());
      plan.action = ActionKind::kPick;
      plan.object = ObjectIndex(name);
      plan.grasp = GraspKind::kPrecision;
      runner.SampleReachablePose(&plan);
      TrialResult result;
      const AttemptOutcome outcome = runner.RunAttempt(plan, &result);
      SCOPED_TRACE(std::string(name) + " trial " + std::to_string(trial) + ": " + outcome.reason);
      EXPECT_EQ(outcome.failure, FailureCause::kNone);
      // Closing exits on the pinch only, so reaching the lift means thumb and index touched.
      EXPECT_NE(std::find(outcome.visited.begin(), outcome.visited.end(), Phase::kLift),
                outcome.visited.end());
    }
  }
}

// Seed 0's first attempt of `trial`, a precision grasp of `object`, its object pose
// sampled by each runner (the mechanism off, on).
std::pair<TrialPlan, TrialPlan> FirstPrecisionAttempts(const TrialRunner& without,
                                                       const TrialRunner& with, std::int64_t trial,
                                                       const char* object) {
  TrialPlan plan = PlanTrial(0, trial, 0, AllObjects(), with.region());
  EXPECT_EQ(plan.object, ObjectIndex(object));
  EXPECT_EQ(plan.grasp, GraspKind::kPrecision);
  TrialPlan plan_without = plan, plan_with = plan;
  without.SampleReachablePose(&plan_without);
  with.SampleReachablePose(&plan_with);
  return {plan_without, plan_with};
}

// pinch_clearance: the first attempts of seed 0's trials 385, 483 and 875 (small disc,
// precision pick) planned the palm at a tilt of 31-44 deg, where the pinch's curled little
// finger lies below the table top, and timed out in the closing: the hand stopped on the
// table short of the disc. With the rule the planner takes a steeper tilt (or another
// position) and the attempt succeeds.
TEST(TrialRunnerTest, PinchClearanceKeepsTheSmallDiscsPinchOffTheTable) {
  TrialRunnerOptions off;
  off.simulator.pinch_clearance.enabled = false;
  TrialRunner without(DefaultRobotModel(), off);
  TrialRunner with(DefaultRobotModel(), TrialRunnerOptions{});
  for (std::int64_t trial : {385, 483, 875}) {
    const auto [plan_without, plan_with] =
        FirstPrecisionAttempts(without, with, trial, "disc_small");
    TrialResult result;
    const AttemptOutcome a = without.RunAttempt(plan_without, &result);
    int observed = 0;
    with.set_frame_observer([&](const World&, int frame, Phase) { EXPECT_EQ(frame, observed++); });
    const AttemptOutcome b = with.RunAttempt(plan_with, &result);
    with.set_frame_observer(nullptr);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": " + a.reason + " / " + b.reason);
    EXPECT_EQ(a.failure, FailureCause::kTimeout);
    EXPECT_EQ(a.failed_phase, static_cast<int>(Phase::kClosing));
    EXPECT_EQ(b.failure, FailureCause::kNone);
    EXPECT_EQ(observed, result.length());  // the observer sees every logged frame
  }
}

// pinch_spin: the first attempts of seed 0's trials 2059 (eat) and 2170 (pick), precision
// grasps of the dumbbell, with the spin left to the IK put the bar at -72 and -45 deg to
// the palm's x axis, a ball over the curled little finger, which touched it first on the
// approach, and timed out in the closing. With the mechanism the planner turns the palm
// and the approach holds the turn: at the first closing frame the bar lies at a positive
// angle (the clear diagonal), and the attempt succeeds.
TEST(TrialRunnerTest, PinchSpinTurnsTheDumbbellOffTheCurledFingers) {
  TrialRunnerOptions off;
  off.simulator.pinch_spin.enabled = false;
  TrialRunner without(DefaultRobotModel(), off);
  TrialRunner with(DefaultRobotModel(), TrialRunnerOptions{});
  for (std::int64_t trial : {2059, 2170}) {
    const auto [plan_without, plan_with] =
        FirstPrecisionAttempts(without, with, trial, "irregular_dumbbell");
    TrialResult result;
    const AttemptOutcome a = without.RunAttempt(plan_without, &result);
    double bar_angle_deg = NAN;
    with.set_frame_observer([&](const World& world, int, Phase phase) {
      if (phase != Phase::kClosing || !std::isnan(bar_angle_deg)) return;
      const Eigen::Matrix3d R_TO =
          world.TcpPose(Tcp::kPalm).linear().transpose() * world.ObjectPose().linear();
      double angle = std::atan2(R_TO(1, 0), R_TO(0, 0)) * 180.0 / M_PI;
      if (angle > 90.0) angle -= 180.0;  // the bar is symmetric under a half turn
      if (angle <= -90.0) angle += 180.0;
      bar_angle_deg = angle;
    });
    const AttemptOutcome b = with.RunAttempt(plan_with, &result);
    with.set_frame_observer(nullptr);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": " + a.reason + " / " + b.reason);
    EXPECT_EQ(a.failure, FailureCause::kTimeout);
    EXPECT_EQ(a.failed_phase, static_cast<int>(Phase::kClosing));
    EXPECT_EQ(b.failure, FailureCause::kNone);
    EXPECT_GT(bar_angle_deg, 0.0);
  }
}

// The mechanism touches only precision grasps of objects with a long axis: a precision
// pick of the small disc gives the same bytes with it on and off.
TEST(TrialRunnerTest, PinchSpinLeavesRoundObjectsAlone) {
  TrialRunnerOptions off;
  off.simulator.pinch_spin.enabled = false;
  TrialRunner without(DefaultRobotModel(), off);
  TrialRunner with(DefaultRobotModel(), TrialRunnerOptions{});
  TrialPlan plan = PlanTrial(0, 385, 0, AllObjects(), with.region());
  ASSERT_EQ(plan.object, ObjectIndex("disc_small"));
  ASSERT_EQ(plan.grasp, GraspKind::kPrecision);
  with.SampleReachablePose(&plan);
  TrialResult a, b;
  without.RunAttempt(plan, &a);
  with.RunAttempt(plan, &b);
  ASSERT_GT(a.length(), 0);
  ASSERT_EQ(a.frames.size(), b.frames.size());
  EXPECT_EQ(0, std::memcmp(a.frames.data(), b.frames.data(), a.frames.size() * sizeof(float)));
}

}  // namespace
}  // namespace nicobench::sim
