#include "sim/control/point_action.h"

namespace nicobench::sim {

// point: preshape, move-to-point, point-hold, point-retract.
// The hand in the point configuration stops 12..16 cm short of the object and above it,
// fingers along the line towards the object, holds, and returns.
ActionScript MakePointAction(const ActionContext& context) {
  ActionScript script;
  script.action = ActionKind::kPoint;
  script.grasp = GraspKind::kPoint;
  script.phases.push_back(PreshapePhase(context, HandConfiguration::kPoint));

  const Eigen::Vector3d p_WO = context.X_WO.translation();
  const Eigen::Vector3d reach = ReachDirection(context, p_WO);
  const double back = 0.12 + 0.04 * context.plan.extra;
  const Eigen::Vector3d p_point = p_WO - back * reach + Eigen::Vector3d(0.0, 0.0, 0.10);
  const Eigen::Vector3d fingers = (p_WO - p_point).normalized();
  // Palm facing down as far as the pointing direction allows.
  const Eigen::Matrix3d R = PalmRotation(-Eigen::Vector3d::UnitZ() + 0.5 * reach, fingers);

  PhaseSpec approach;
  approach.label = Phase::kMoveToPoint;
  approach.arm.mode = ArmGoal::Mode::kAbsolute;
  approach.arm.pose = PoseAt(p_point + context.plan.waypoint_jitter[1], R);
  approach.arm.duration = PhaseDuration(context, 1, 1.3);
  approach.position_tolerance_m = 0.02;
  approach.timeout = 4.0;
  script.phases.push_back(approach);

  PhaseSpec hold;
  hold.label = Phase::kPointHold;
  hold.hold = PhaseDuration(context, 2, 1.5);
  hold.position_tolerance_m = 0.03;
  hold.timeout = 4.0;
  script.phases.push_back(hold);

  PhaseSpec retract;
  retract.label = Phase::kPointRetract;
  retract.arm.mode = ArmGoal::Mode::kAbsolute;
  retract.arm.pose = ReadyPose(context);
  retract.arm.duration = PhaseDuration(context, 3, 1.3);
  retract.position_tolerance_m = 0.03;
  retract.timeout = 3.5;
  script.phases.push_back(retract);
  return script;
}

}  // namespace nicobench::sim
