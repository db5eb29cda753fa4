#include "sim/control/eat_action.h"

namespace nicobench::sim {

// eat (the paper's sequence): preshape, move-to-grasp, closing, move-to-eat, eat-hold,
// open-after-eat.
ActionScript MakeEatAction(const ActionContext& context) {
  ActionScript script;
  script.action = ActionKind::kEat;
  script.grasp = context.plan.grasp;
  script.phases.push_back(PreshapePhase(context, HandConfiguration::kOpen));
  AppendReachAndGrasp(context, &script);
  const double carry = CarryDistance(context);

  // To the mouth, lifting the object up and back in one smooth arc.
  PhaseSpec to_mouth;
  to_mouth.label = Phase::kMoveToEat;
  to_mouth.arm.mode = ArmGoal::Mode::kAbsolute;
  to_mouth.arm.pose =
      PoseAt(context.p_W_mouth + context.plan.waypoint_jitter[2], GraspPose(context).linear());
  to_mouth.arm.duration = PhaseDuration(context, 3, 1.4);
  to_mouth.carrying = true;
  to_mouth.carry_distance_m = carry;
  to_mouth.position_tolerance_m = 0.03;
  to_mouth.timeout = 3.5;
  script.phases.push_back(to_mouth);

  PhaseSpec hold;
  hold.label = Phase::kEatHold;
  hold.hold = PhaseDuration(context, 4, 0.8);
  hold.carrying = true;
  hold.carry_distance_m = carry;
  hold.position_tolerance_m = 0.03;
  hold.timeout = 3.0;
  script.phases.push_back(hold);

  // Open the hand; the phase ends once the object has left it.
  PhaseSpec open;
  open.label = Phase::kOpenAfterEat;
  open.hand.keep = false;
  open.hand.target = SynergyFor(HandConfiguration::kOpen);
  open.hand.duration = PhaseDuration(context, 5, 0.6);
  open.exit = ExitCondition::kReleased;
  open.hold = 0.15;
  open.timeout = 2.5;
  script.phases.push_back(open);
  return script;
}

}  // namespace nicobench::sim
