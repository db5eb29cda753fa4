#include "sim/control/place_action.h"

#include <cmath>

namespace nicobench::sim {

// place: preshape, move-to-grasp, closing, lift, transport, lower, release, place-retract.
ActionScript MakePlaceAction(const ActionContext& context) {
  ActionScript script;
  script.action = ActionKind::kPlace;
  script.grasp = context.plan.grasp;
  script.phases.push_back(PreshapePhase(context, context.grasp_preshape));
  AppendReachAndGrasp(context, &script);
  const double carry = CarryDistance(context);
  const Eigen::Isometry3d X_WG = context.X_WT_grasp;
  const double lift_height = 0.08;

  PhaseSpec lift;
  lift.label = Phase::kLift;
  lift.arm.mode = ArmGoal::Mode::kRelative;
  lift.arm.pose.translation() = Eigen::Vector3d(0.0, 0.0, lift_height);
  lift.arm.duration = PhaseDuration(context, 3, 0.45);
  lift.carrying = true;
  lift.carry_distance_m = carry;
  lift.timeout = 3.0;
  script.phases.push_back(lift);

  // Carry the object sideways (to the left or right by 8..12 cm, towards the middle of
  // the table), keeping it lifted.
  const double side = X_WG.translation().y() > context.p_W_shoulder.y() - 0.05 ? -1.0 : 1.0;
  const double shift = 0.08 + 0.04 * context.plan.extra;
  Eigen::Vector3d p_place =
      X_WG.translation() + Eigen::Vector3d(0.0, side * shift, 0.0) +
      context.plan.waypoint_jitter[2].cwiseProduct(Eigen::Vector3d(1.0, 1.0, 0.0));
  PhaseSpec transport;
  transport.label = Phase::kTransport;
  transport.arm.mode = ArmGoal::Mode::kAbsolute;
  transport.arm.pose = PoseAt(p_place + Eigen::Vector3d(0.0, 0.0, lift_height), X_WG.linear());
  transport.arm.duration = PhaseDuration(context, 4, 0.7);
  transport.carrying = true;
  transport.carry_distance_m = carry;
  transport.timeout = 3.0;
  script.phases.push_back(transport);

  PhaseSpec lower;
  lower.label = Phase::kLower;
  lower.arm.mode = ArmGoal::Mode::kAbsolute;
  lower.arm.pose = PoseAt(p_place + Eigen::Vector3d(0.0, 0.0, 0.005), X_WG.linear());
  lower.arm.duration = PhaseDuration(context, 5, 0.5);
  lower.carrying = true;
  lower.carry_distance_m = carry;
  lower.timeout = 3.0;
  script.phases.push_back(lower);

  // Open the hand while easing the palm up, so no finger or palm stays on the object.
  PhaseSpec release;
  release.label = Phase::kRelease;
  release.arm.mode = ArmGoal::Mode::kRelative;
  release.arm.pose.translation() = Eigen::Vector3d(0.0, 0.0, 0.025);
  release.arm.duration = PhaseDuration(context, 6, 0.4);
  release.hand.keep = false;
  release.hand.target = SynergyFor(HandConfiguration::kOpen);
  release.hand.duration = PhaseDuration(context, 6, 0.4);
  release.exit = ExitCondition::kReleased;
  release.hold = 0.1;
  release.timeout = 2.5;
  script.phases.push_back(release);

  PhaseSpec retract;
  retract.label = Phase::kPlaceRetract;
  retract.arm.mode = ArmGoal::Mode::kAbsolute;
  retract.arm.pose = ReadyPose(context);
  retract.arm.duration = PhaseDuration(context, 7, 0.7);
  retract.arm.arc_height_m = 0.04;
  retract.timeout = 3.0;
  script.phases.push_back(retract);
  return script;
}

}  // namespace nicobench::sim
