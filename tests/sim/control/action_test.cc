// The action state machines on an ideal plant (the palm follows the command exactly, the
// object follows the palm once grasped): every action runs its phase sequence in order
// and ends in its final phase; exits and failures fire on the sensed conditions.
#include "sim/control/action.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "datasets/labels.h"
#include "sim/control/action_context.h"
#include "sim/control/trial_plan.h"

namespace nicobench::sim {
namespace {

constexpr double kDt = 1.0 / 60.0;

ObjectSpec TestObject() {
  ObjectSpec spec;
  spec.name = "cube_medium";
  spec.shape_class = ShapeClass::kCube;
  spec.size_class = SizeClass::kMedium;
  spec.mass_kg = 0.1;
  spec.height_m = 0.05;
  spec.rest_height_m = 0.025;
  spec.bounding_radius_m = 0.0433;
  spec.grasp_width_m = 0.05;
  return spec;
}

std::vector<ObjectSpec> TestObjects(int n) {
  std::vector<ObjectSpec> objects(static_cast<std::size_t>(n), TestObject());
  return objects;
}

ActionContext TestContext(const TrialPlan& plan, const ObjectSpec& object) {
  ActionContext context;
  context.plan = plan;
  context.object = &object;
  context.table_top_z = 0.55;
  context.X_WO.translation() = Eigen::Vector3d(plan.object_x, plan.object_y, 0.575);
  context.X_WO.linear() =
      Eigen::AngleAxisd(plan.object_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  context.X_WT_home.translation() = Eigen::Vector3d(0.16, -0.15, 0.68);
  context.X_WT_home.linear() = PalmRotation(-Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX());
  context.p_W_shoulder = Eigen::Vector3d(0.027, -0.05, 0.749);
  context.p_W_mouth = Eigen::Vector3d(0.30, -0.06, 0.80);
  context.pinch_aim.enabled = true;  // off by default in the generator; these tests cover it
  context.X_WT_grasp = GraspPoseAtTilt(context, 60.0);
  context.X_WT_pregrasp = PregraspPose(context.X_WT_grasp);
  context.grasp_preshape = GraspPreshape(plan.grasp, context.pinch_aim);
  context.grasp_closed = GraspClosed(plan.grasp, context.pinch_aim);
  return context;
}

struct IdealRun {
  std::vector<Phase> frame_phases;
  ActionRunner runner;
};

// Plant: the palm is where it was commanded; the object sits still until the closing
// phase has run 0.2 s with the palm on it, then moves with the palm until the hand opens
// (then it falls to the table).
// Contact = palm within the object's bounding radius, or the object held.
IdealRun RunIdeal(const ActionContext& context, bool grasp_ever = true, bool follow_palm = true,
                  int max_frames = 1200) {
  ActionScript script = MakeAction(context);
  ActionRunner runner(script, context.X_WT_home, SynergyFor(HandConfiguration::kOpen));
  std::vector<Phase> phases;
  Eigen::Isometry3d X_WT = context.X_WT_home;
  Eigen::Vector3d p_WO = context.X_WO.translation();
  Eigen::Vector3d p_TO = Eigen::Vector3d::Zero();
  bool held = false;
  double closing_since = -1.0;
  for (int frame = 0; frame < max_frames; ++frame) {
    const double t = frame * kDt;
    SensedState s;
    s.time = t;
    s.X_WT = X_WT;
    s.p_WO = p_WO;
    const bool near = (p_WO - X_WT.translation()).norm() < context.object->bounding_radius_m;
    s.object_contact = near || held;
    s.grasp_contact = held;
    runner.Update(s);
    if (runner.finished() || runner.failure() != FailureCause::kNone) break;
    phases.push_back(runner.phase());
    const ControlCommand command = runner.CommandAt(t + kDt);
    X_WT = command.X_WT;
    // Grasp and release.
    const Phase phase = runner.phase();
    if (phase == Phase::kClosing) {
      if (closing_since < 0) closing_since = t;
      if (grasp_ever && t - closing_since >= 0.2 && !held) {
        held = true;
        p_TO = p_WO - X_WT.translation();
      }
    }
    if ((phase == Phase::kRelease || phase == Phase::kOpenAfterEat) && held) {
      // Released: the object falls back to the table.
      held = false;
      p_WO.z() = context.X_WO.translation().z();
    }
    if (held && follow_palm) p_WO = X_WT.translation() + p_TO;
  }
  return IdealRun{std::move(phases), std::move(runner)};
}

TrialPlan Plan(std::uint64_t seed, std::int64_t trial) {
  return PlanTrial(seed, trial, 0, TestObjects(14), TableRegion{0.20, 0.32, -0.25, -0.05});
}

TEST(ActionTest, EveryActionRunsItsSequenceInOrderAndEndsInItsFinalPhase) {
  for (std::uint64_t seed : {1ull, 7ull, 12345ull}) {
    for (std::int64_t trial = 0; trial < 14; ++trial) {
      const TrialPlan plan = Plan(seed, trial);
      const ObjectSpec object = TestObject();
      const IdealRun run = RunIdeal(TestContext(plan, object));
      const std::string where = std::string(ActionName(plan.action)) + " seed " +
                                std::to_string(seed) + " trial " + std::to_string(trial);
      ASSERT_TRUE(run.runner.finished()) << where << ": " << run.runner.failure_reason();
      EXPECT_EQ(run.runner.visited(), PhaseSequence(plan.action)) << where;
      // Frame labels: non-decreasing positions in the sequence, starting with preshape,
      // ending with the final phase.
      ASSERT_FALSE(run.frame_phases.empty());
      EXPECT_EQ(run.frame_phases.front(), Phase::kPreshape) << where;
      EXPECT_EQ(run.frame_phases.back(), PhaseSequence(plan.action).back()) << where;
      // Trials last about 5 s (the paper's 306 frames on average), for every action.
      EXPECT_GT(run.frame_phases.size(), 220u) << where;
      EXPECT_LT(run.frame_phases.size(), 400u) << where;
    }
  }
}

TEST(ActionTest, EatIsThePapersSequence) {
  std::vector<std::string> names;
  for (Phase p : PhaseSequence(ActionKind::kEat)) names.emplace_back(PhaseName(p));
  EXPECT_EQ(names, (std::vector<std::string>{"preshape", "move-to-grasp", "closing", "move-to-eat",
                                             "eat-hold", "open-after-eat"}));
}

TEST(ActionTest, SequencesAndNamesAgreeWithTheDatasetVocabulary) {
  for (int a = 0; a < kActionCount; ++a) {
    std::vector<int> ours;
    for (Phase p : PhaseSequence(static_cast<ActionKind>(a))) ours.push_back(static_cast<int>(p));
    EXPECT_EQ(ours, nicobench::PhaseSequence(a)) << a;
  }
  // 27 distinct labels across the 7 actions, every one used.
  std::vector<bool> used(kPhaseCount, false);
  for (int a = 0; a < kActionCount; ++a) {
    for (Phase p : PhaseSequence(static_cast<ActionKind>(a))) used[static_cast<int>(p)] = true;
    EXPECT_EQ(PhaseSequence(static_cast<ActionKind>(a)).front(), Phase::kPreshape);
  }
  for (int p = 0; p < kPhaseCount; ++p) EXPECT_TRUE(used[p]) << PhaseNames()[p];
  EXPECT_EQ(PhaseName(Phase::kLowerArm), "lower-arm");
  EXPECT_EQ(ActionName(ActionKind::kWave), "wave");
  EXPECT_EQ(GraspName(GraspKind::kPrecision), "precision");
}

TEST(ActionTest, NoGraspContactTimesOutInClosing) {
  const TrialPlan plan = Plan(3, 0);  // trial 0 is a pick
  ASSERT_EQ(plan.action, ActionKind::kPick);
  const ObjectSpec object = TestObject();
  const IdealRun run = RunIdeal(TestContext(plan, object), /*grasp_ever=*/false);
  EXPECT_EQ(run.runner.failure(), FailureCause::kTimeout);
  EXPECT_EQ(run.runner.phase(), Phase::kClosing);
  EXPECT_NE(run.runner.failure_reason().find("closing"), std::string::npos);
}

TEST(ActionTest, ObjectLeftBehindIsADrop) {
  const TrialPlan plan = Plan(3, 2);  // trial 2 is a place
  ASSERT_EQ(plan.action, ActionKind::kPlace);
  const ObjectSpec object = TestObject();
  const IdealRun run = RunIdeal(TestContext(plan, object), true, /*follow_palm=*/false);
  EXPECT_EQ(run.runner.failure(), FailureCause::kObjectDropped);
  EXPECT_EQ(run.runner.phase(), Phase::kLift);
}

TEST(ActionTest, HoldCountsWholeFramesAndCommandsAreContinuousAcrossPhases) {
  const TrialPlan plan = Plan(5, 5);  // point
  ASSERT_EQ(plan.action, ActionKind::kPoint);
  const ObjectSpec object = TestObject();
  const ActionContext context = TestContext(plan, object);
  ActionRunner runner(MakeAction(context), context.X_WT_home, SynergyFor(HandConfiguration::kOpen));
  Eigen::Isometry3d X_WT = context.X_WT_home;
  Eigen::Vector3d last = X_WT.translation();
  double max_step = 0.0;
  for (int frame = 0; frame < 1000 && !runner.finished(); ++frame) {
    SensedState s;
    s.time = frame * kDt;
    s.X_WT = X_WT;
    s.p_WO = context.X_WO.translation();
    runner.Update(s);
    X_WT = runner.CommandAt(s.time + kDt).X_WT;
    max_step = std::max(max_step, (X_WT.translation() - last).norm());
    last = X_WT.translation();
  }
  ASSERT_TRUE(runner.finished());
  // No jumps: at most ~1.9 x the mean speed of the longest move (< 1 m/s) per frame.
  EXPECT_LT(max_step, 1.0 * kDt);
}

TEST(ActionTest, WaveOscillatesAndReturnsToItsGoal) {
  PhaseSpec wave;
  wave.label = Phase::kWave;
  wave.arm.duration = 2.0;
  wave.arm.oscillation_axis = Eigen::Vector3d::UnitY();
  wave.arm.oscillation_amplitude_m = 0.05;
  wave.arm.oscillation_cycles = 3;
  ActionScript script;
  script.phases.push_back(wave);
  ActionRunner runner(script, Eigen::Isometry3d::Identity(), Synergy{});
  double max_y = 0.0, min_y = 0.0;
  for (int i = 0; i <= 120; ++i) {
    const double y = runner.CommandAt(i * kDt).X_WT.translation().y();
    max_y = std::max(max_y, y);
    min_y = std::min(min_y, y);
  }
  EXPECT_GT(max_y, 0.04);
  EXPECT_LT(min_y, -0.04);
  EXPECT_NEAR(runner.CommandAt(2.0).X_WT.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(runner.CommandAt(0.0).X_WT.translation().y(), 0.0, 1e-12);
}

// A fixed-spin phase with a via point: the transport to the via leaves the spin to the IK
// (holding_spin false); from the via on the IK holds it, and the approach turns the palm
// from the spin it measured there (20 deg off the goal's, as a free IK may leave it) to
// the goal's, keeping the normal and the via's position: no jump in the command.
TEST(ActionTest, FixedSpinHoldsFromTheViaAndTurnsFromTheMeasuredSpin) {
  const Eigen::Matrix3d R_goal = TiltedPalm(60.0);
  const Eigen::Vector3d z = R_goal.col(2);
  const Eigen::Matrix3d R_arrived = Eigen::AngleAxisd(0.35, z).toRotationMatrix() * R_goal;
  PhaseSpec reach;
  reach.label = Phase::kMoveToGrasp;
  reach.arm.mode = ArmGoal::Mode::kAbsolute;
  reach.arm.pose.linear() = R_goal;
  reach.arm.pose.translation() = Eigen::Vector3d(0.3, -0.1, 0.8);
  reach.arm.has_via = true;
  reach.arm.via = reach.arm.pose;
  reach.arm.via.translation() -= 0.05 * z;
  reach.arm.via_fraction = 0.5;
  reach.arm.duration = 1.0;
  reach.arm.fixed_spin = true;
  reach.timeout = 5.0;
  ActionScript script;
  script.phases.push_back(reach);
  Eigen::Isometry3d X_start = reach.arm.via;
  X_start.translation() += Eigen::Vector3d(0.0, 0.0, 0.1);
  ActionRunner runner(script, X_start, Synergy{});
  SensedState s;
  s.X_WT = X_start;
  s.X_WT.linear() = R_arrived;  // the palm's spin, as the free IK left it
  for (int frame = 0; frame * kDt < 0.5 - 1e-9; ++frame) {
    s.time = frame * kDt;
    runner.Update(s);
    EXPECT_FALSE(runner.holding_spin()) << s.time;
  }
  s.time = 0.5;
  s.X_WT.translation() = reach.arm.via.translation();
  runner.Update(s);
  ASSERT_TRUE(runner.holding_spin());
  const ControlCommand at_via = runner.CommandAt(0.5);
  EXPECT_NEAR((at_via.X_WT.translation() - reach.arm.via.translation()).norm(), 0.0, 1e-12);
  EXPECT_NEAR(at_via.X_WT.linear().col(0).dot(R_arrived.col(0)), 1.0, 1e-12);
  EXPECT_NEAR(at_via.X_WT.linear().col(2).dot(z), 1.0, 1e-12);
  const ControlCommand at_goal = runner.CommandAt(1.0);
  EXPECT_NEAR((at_goal.X_WT.linear() - R_goal).norm(), 0.0, 1e-9);
  // Without fixed_spin the runner never asks for it.
  script.phases[0].arm.fixed_spin = false;
  ActionRunner free_runner(script, X_start, Synergy{});
  s.time = 0.6;
  free_runner.Update(s);
  EXPECT_FALSE(free_runner.holding_spin());
}

// SpinCorrection keeps a palm point where the goal puts it, whatever spin the palm takes
// about its normal (analytic: the corrected palm turned by the spin puts the point there).
TEST(SpinCorrectionTest, KeepsThePointOnTargetForAnySpin) {
  const Eigen::Matrix3d R_goal = TiltedPalm(60.0);
  const Eigen::Vector3d p_T(0.036, -0.013, 0.030);
  EXPECT_LT(SpinCorrection(R_goal, R_goal, p_T).norm(), 1e-12);
  for (double spin_deg : {-35.0, -10.0, 5.0, 25.0, 90.0}) {
    const Eigen::Matrix3d R_spun =
        Eigen::AngleAxisd(spin_deg * M_PI / 180.0, R_goal.col(2)).toRotationMatrix() * R_goal;
    const Eigen::Vector3d shift = SpinCorrection(R_goal, R_spun, p_T);
    EXPECT_LT((shift + R_spun * p_T - R_goal * p_T).norm(), 1e-12) << spin_deg;
    // Only the spin counts: a tilt of the measured normal leaves the shift unchanged.
    const Eigen::Matrix3d R_tilted =
        Eigen::AngleAxisd(0.1, R_goal.col(0)).toRotationMatrix() * R_spun;
    EXPECT_LT((SpinCorrection(R_goal, R_tilted, p_T) - shift).norm(), 0.002) << spin_deg;
  }
}

// The pinch point of a precision grasp lies on the object's graspable part: inside the
// disc (at its centre, half its thickness from either face) and on the dumbbell's bar
// axis, for the planned palm and for a palm that took another spin (the runner's aim).
TEST(SpinCorrectionTest, PinchPointLiesOnTheDiscAndOnTheBar) {
  for (const char* name : {"disc_small", "irregular_dumbbell"}) {
    const ObjectSpec& object = ObjectByName(name);
    TrialPlan plan;
    plan.action = ActionKind::kPick;
    plan.grasp = GraspKind::kPrecision;
    plan.object_x = 0.20;
    plan.object_y = -0.25;
    plan.object_yaw = 0.7;
    ActionContext context = TestContext(plan, object);
    context.X_WO.translation().z() = context.table_top_z + object.rest_height_m;
    const Eigen::Isometry3d X_WT = GraspPoseAtTilt(context, 60.0);
    const Eigen::Vector3d p_T = GraspPointInPalm(object, GraspType::kPrecision);
    for (double spin_deg : {0.0, 20.0, -30.0}) {
      Eigen::Isometry3d X = X_WT;
      X.linear() = Eigen::AngleAxisd(spin_deg * M_PI / 180.0, X_WT.linear().col(2)) * X_WT.linear();
      X.translation() += SpinCorrection(X_WT.linear(), X.linear(), p_T);
      const Eigen::Vector3d p_O = context.X_WO.inverse() * (X * p_T);
      SCOPED_TRACE(std::string(name) + " spin " + std::to_string(spin_deg));
      if (object.shape_class == ShapeClass::kDisc) {
        const CollisionPrimitive& disc = object.primitives.front();  // radius, height
        EXPECT_LT(std::hypot(p_O.x(), p_O.y()), disc.size.x());
        EXPECT_LT(std::abs(p_O.z()), 0.5 * disc.size.y());
      } else {
        // The bar runs along the object's x axis; its radius is the capsule's.
        EXPECT_LT(std::hypot(p_O.y(), p_O.z()), 1e-9);
        EXPECT_LT(std::abs(p_O.x()), 1e-9);
      }
    }
  }
}

// power_aim: the move to a power grasp aims the object's site in the palm, so a palm
// that takes another spin about its normal still brings the object's centre there (the
// runner measures the spin each frame); off, the move aims the palm alone.
TEST(SpinCorrectionTest, PowerAimKeepsTheObjectAtItsSiteInThePalm) {
  const ObjectSpec& object = ObjectByName("cube_small");
  TrialPlan plan;
  plan.action = ActionKind::kPick;
  plan.grasp = GraspKind::kPower;
  plan.object_x = 0.20;
  plan.object_y = -0.25;
  ActionContext context = TestContext(plan, object);
  context.X_WO.translation().z() = context.table_top_z + object.rest_height_m;
  context.X_WT_grasp = GraspPoseAtTilt(context, 60.0);
  const Eigen::Vector3d p_T = GraspPointInPalm(object, GraspType::kPower);
  for (bool on : {false, true}) {
    context.power_aim = on;
    const ActionScript script = MakeAction(context);
    const PhaseSpec& reach = script.phases[1];
    ASSERT_EQ(reach.label, Phase::kMoveToGrasp);
    EXPECT_EQ(reach.arm.aim_point_T, on ? p_T : Eigen::Vector3d::Zero());
  }
  // The site is off the palm normal (along the fingers), so a spin moves it unless aimed.
  const Eigen::Isometry3d& X = context.X_WT_grasp;
  const Eigen::Matrix3d R_spun =
      Eigen::AngleAxisd(25.0 * M_PI / 180.0, X.linear().col(2)).toRotationMatrix() * X.linear();
  const Eigen::Vector3d site_unaimed = X.translation() + R_spun * p_T;
  const Eigen::Vector3d site_aimed = site_unaimed + SpinCorrection(X.linear(), R_spun, p_T);
  EXPECT_GT((site_unaimed - context.X_WO.translation()).norm(), 0.010);
  EXPECT_LT((site_aimed - context.X_WO.translation()).norm(), 1e-9);
}

}  // namespace
}  // namespace nicobench::sim
