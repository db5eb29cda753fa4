#include "sim/control/tap_action.h"

namespace nicobench::sim {

// tap: preshape, move-to-tap, tap-down, tap-up, tap-retract.
// The hand in the tap configuration (index extended) goes above the object, moves down
// until the index touches the object's top, comes back up and returns.
ActionScript MakeTapAction(const ActionContext& context) {
  ActionScript script;
  script.action = ActionKind::kTap;
  script.grasp = GraspKind::kTap;
  script.phases.push_back(PreshapePhase(context, HandConfiguration::kTap));

  const ObjectSpec& object = *context.object;
  const Eigen::Vector3d p_WO = context.X_WO.translation();
  const Eigen::Matrix3d R = PalmRotation(-Eigen::Vector3d::UnitZ(), ReachDirection(context, p_WO));
  const double top = p_WO.z() + 0.5 * object.height_m;
  // The palm TCP rides above the index tip; hover 4 cm higher than touching would need.
  const Eigen::Vector3d p_hover = p_WO + Eigen::Vector3d(-0.03, 0.0, top - p_WO.z() + 0.08);

  PhaseSpec approach;
  approach.label = Phase::kMoveToTap;
  approach.arm.mode = ArmGoal::Mode::kAbsolute;
  approach.arm.pose = PoseAt(
      p_hover + context.plan.waypoint_jitter[1].cwiseProduct(Eigen::Vector3d(0.5, 0.5, 0.5)), R);
  approach.arm.duration = PhaseDuration(context, 1, 1.3);
  approach.arm.arc_height_m = 0.04;
  approach.position_tolerance_m = 0.015;
  approach.hold = 0.1;
  approach.timeout = 4.0;
  script.phases.push_back(approach);

  PhaseSpec down;
  down.label = Phase::kTapDown;
  down.arm.mode = ArmGoal::Mode::kRelative;
  down.arm.pose.translation() = Eigen::Vector3d(0.0, 0.0, -0.09);
  down.arm.duration = PhaseDuration(context, 2, 0.8);
  down.exit = ExitCondition::kContact;
  down.hold = 0.0;
  down.timeout = 2.0;
  script.phases.push_back(down);

  PhaseSpec up;
  up.label = Phase::kTapUp;
  up.arm.mode = ArmGoal::Mode::kRelative;
  up.arm.pose.translation() = Eigen::Vector3d(0.0, 0.0, 0.06) + context.plan.waypoint_jitter[2];
  up.arm.duration = PhaseDuration(context, 3, 0.6);
  up.hold = PhaseDuration(context, 3, 0.4);
  up.position_tolerance_m = 0.03;
  up.timeout = 3.0;
  script.phases.push_back(up);

  PhaseSpec retract;
  retract.label = Phase::kTapRetract;
  retract.arm.mode = ArmGoal::Mode::kAbsolute;
  retract.arm.pose = ReadyPose(context);
  retract.arm.duration = PhaseDuration(context, 4, 1.2);
  retract.position_tolerance_m = 0.03;
  retract.timeout = 3.5;
  script.phases.push_back(retract);
  return script;
}

}  // namespace nicobench::sim
