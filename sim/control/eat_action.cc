#include "sim/control/eat_action.h"

namespace nicobench::sim {

// eat (the paper's sequence): preshape, move-to-grasp, closing, move-to-eat, eat-hold,
// open-after-eat.
ActionScript MakeEatAction(const ActionContext& context) {
  ActionScript script;
  script.action = ActionKind::kEat;
  script.grasp = context.plan.grasp;
  script.phases.push_back(PreshapePhase(context, context.grasp_preshape));
  AppendReachAndGrasp(context, &script);
  const double carry = CarryDistance(context);

  // To the mouth, lifting the object up and back in one smooth arc.
  PhaseSpec to_mouth;
  to_mouth.label = Phase::kMoveToEat;
  to_mouth.arm.mode = ArmGoal::Mode::kAbsolute;
  to_mouth.arm.pose = PoseAt(context.p_W_mouth + context.plan.waypoint_jitter[2], TiltedPalm(0.0));
  to_mouth.arm.duration = PhaseDuration(context, 3, 1.4);
  to_mouth.carrying = true;
  to_mouth.carry_distance_m = carry;
  to_mouth.timeout = 2.8;
  script.phases.push_back(to_mouth);

  PhaseSpec hold;
  hold.label = Phase::kEatHold;
  hold.hold = PhaseDuration(context, 4, 0.8);
  hold.carrying = true;
  hold.carry_distance_m = carry;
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
