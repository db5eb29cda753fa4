#include "sim/control/pick_action.h"

namespace nicobench::sim {

// pick: preshape, move-to-grasp, closing, lift, pick-hold, pick-return.
ActionScript MakePickAction(const ActionContext& context) {
  ActionScript script;
  script.action = ActionKind::kPick;
  script.grasp = context.plan.grasp;
  script.phases.push_back(PreshapePhase(context, HandConfiguration::kOpen));
  AppendReachAndGrasp(context, &script);
  const double carry = CarryDistance(context);

  PhaseSpec lift;
  lift.label = Phase::kLift;
  lift.arm.mode = ArmGoal::Mode::kRelative;
  lift.arm.pose.translation() = Eigen::Vector3d(0.0, 0.0, 0.10) + context.plan.waypoint_jitter[2];
  lift.arm.duration = PhaseDuration(context, 3, 0.8);
  lift.carrying = true;
  lift.carry_distance_m = carry;
  lift.position_tolerance_m = 0.03;
  lift.timeout = 3.0;
  script.phases.push_back(lift);

  PhaseSpec hold;
  hold.label = Phase::kPickHold;
  hold.hold = PhaseDuration(context, 4, 0.6);
  hold.carrying = true;
  hold.carry_distance_m = carry;
  hold.position_tolerance_m = 0.03;
  hold.timeout = 3.0;
  script.phases.push_back(hold);

  // Bring the object back towards the body, above the ready pose.
  PhaseSpec back;
  back.label = Phase::kPickReturn;
  back.arm.mode = ArmGoal::Mode::kAbsolute;
  back.arm.pose = ReadyPose(context);
  back.arm.pose.translation() += Eigen::Vector3d(0.04, 0.0, 0.06) + context.plan.waypoint_jitter[3];
  back.arm.pose.linear() = GraspPose(context).linear();
  back.arm.duration = PhaseDuration(context, 5, 1.1);
  back.carrying = true;
  back.carry_distance_m = carry;
  back.position_tolerance_m = 0.03;
  back.timeout = 3.5;
  script.phases.push_back(back);
  return script;
}

}  // namespace nicobench::sim
