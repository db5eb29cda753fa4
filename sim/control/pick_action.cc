#include "sim/control/pick_action.h"

namespace nicobench::sim {

// pick: preshape, move-to-grasp, closing, lift, pick-hold, pick-return.
ActionScript MakePickAction(const ActionContext& context) {
  ActionScript script;
  script.action = ActionKind::kPick;
  script.grasp = context.plan.grasp;
  script.phases.push_back(PreshapePhase(context, context.grasp_preshape));
  AppendReachAndGrasp(context, &script);
  const double carry = CarryDistance(context);

  PhaseSpec lift;
  lift.label = Phase::kLift;
  lift.arm.mode = ArmGoal::Mode::kRelative;
  lift.arm.pose.translation() = Eigen::Vector3d(0.0, 0.0, 0.10) + context.plan.waypoint_jitter[2];
  lift.arm.duration = PhaseDuration(context, 3, 0.7);
  lift.carrying = true;
  lift.carry_distance_m = carry;
  lift.timeout = 3.0;
  script.phases.push_back(lift);

  PhaseSpec hold;
  hold.label = Phase::kPickHold;
  hold.hold = PhaseDuration(context, 4, 0.5);
  hold.carrying = true;
  hold.carry_distance_m = carry;
  hold.timeout = 3.0;
  script.phases.push_back(hold);

  // Bring the object back towards the body, above the ready pose.
  PhaseSpec back;
  back.label = Phase::kPickReturn;
  back.arm.mode = ArmGoal::Mode::kAbsolute;
  back.arm.pose = ReadyPose(context);
  back.arm.pose.translation() += Eigen::Vector3d(0.04, 0.0, 0.06) + context.plan.waypoint_jitter[3];
  back.arm.pose.linear() = context.X_WT_grasp.linear();
  back.arm.duration = PhaseDuration(context, 5, 0.9);
  back.carrying = true;
  back.carry_distance_m = carry;
  back.timeout = 2.8;
  script.phases.push_back(back);
  return script;
}

}  // namespace nicobench::sim
