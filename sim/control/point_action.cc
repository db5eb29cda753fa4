#include "sim/control/point_action.h"

namespace nicobench::sim {

// point: preshape, move-to-point, point-hold, point-retract.
// The hand in the point configuration stops 12..16 cm from the object, above it and to
// its right, holds, and returns.
ActionScript MakePointAction(const ActionContext& context) {
  ActionScript script;
  script.action = ActionKind::kPoint;
  script.grasp = GraspKind::kPoint;
  script.phases.push_back(PreshapePhase(context, SynergyFor(HandConfiguration::kPoint)));

  // The hand stops above and to the right of the object, 12..16 cm from it.
  const Eigen::Vector3d p_WO = context.X_WO.translation();
  const double back = 0.08 + 0.04 * context.plan.extra;
  const Eigen::Vector3d p_point = p_WO + Eigen::Vector3d(-0.03, -back, 0.08);
  const Eigen::Matrix3d R = TiltedPalm(35.0);

  PhaseSpec approach;
  approach.label = Phase::kMoveToPoint;
  approach.arm.mode = ArmGoal::Mode::kAbsolute;
  approach.arm.pose = PoseAt(p_point + context.plan.waypoint_jitter[1], R);
  approach.arm.duration = PhaseDuration(context, 1, 1.3);
  approach.timeout = 3.0;
  script.phases.push_back(approach);

  PhaseSpec hold;
  hold.label = Phase::kPointHold;
  hold.hold = PhaseDuration(context, 2, 1.5);
  hold.timeout = 3.0;
  script.phases.push_back(hold);

  PhaseSpec retract;
  retract.label = Phase::kPointRetract;
  retract.arm.mode = ArmGoal::Mode::kAbsolute;
  retract.arm.pose = ReadyPose(context);
  retract.arm.duration = PhaseDuration(context, 3, 1.3);
  retract.timeout = 2.8;
  script.phases.push_back(retract);
  return script;
}

}  // namespace nicobench::sim
