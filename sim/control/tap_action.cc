#include "sim/control/tap_action.h"

namespace nicobench::sim {

// tap: preshape, move-to-tap, tap-down, tap-up, tap-retract.
// The hand in the tap configuration (index extended) goes above the object, moves down
// until the index touches the object's top, comes back up and returns.
ActionScript MakeTapAction(const ActionContext& context) {
  ActionScript script;
  script.action = ActionKind::kTap;
  script.grasp = GraspKind::kTap;
  script.phases.push_back(PreshapePhase(context, SynergyFor(HandConfiguration::kTap)));

  const ObjectSpec& object = *context.object;
  const Eigen::Vector3d p_WO = context.X_WO.translation();
  // Palm nearly facing down over the object.
  const Eigen::Matrix3d R = TiltedPalm(75.0);
  const double top = p_WO.z() + 0.5 * object.height_m;
  // Hover 6 cm over the object's top, then down until the hand touches it.
  const Eigen::Vector3d p_hover(p_WO.x(), p_WO.y() - 0.01, top + 0.06);

  PhaseSpec approach;
  approach.label = Phase::kMoveToTap;
  approach.arm.mode = ArmGoal::Mode::kAbsolute;
  approach.arm.pose = PoseAt(
      p_hover + context.plan.waypoint_jitter[1].cwiseProduct(Eigen::Vector3d(0.5, 0.5, 0.5)), R);
  approach.arm.duration = PhaseDuration(context, 1, 1.3);
  approach.arm.arc_height_m = 0.04;
  approach.hold = 0.1;
  approach.timeout = 3.0;
  script.phases.push_back(approach);

  PhaseSpec down;
  down.label = Phase::kTapDown;
  down.arm.mode = ArmGoal::Mode::kRelative;
  down.arm.pose.translation() = Eigen::Vector3d(0.0, 0.0, -0.08);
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
  up.timeout = 3.0;
  script.phases.push_back(up);

  PhaseSpec retract;
  retract.label = Phase::kTapRetract;
  retract.arm.mode = ArmGoal::Mode::kAbsolute;
  retract.arm.pose = ReadyPose(context);
  retract.arm.duration = PhaseDuration(context, 4, 1.2);
  retract.timeout = 2.8;
  script.phases.push_back(retract);
  return script;
}

}  // namespace nicobench::sim
