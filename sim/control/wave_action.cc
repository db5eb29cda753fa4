#include "sim/control/wave_action.h"

#include <cmath>

namespace nicobench::sim {

// wave: preshape, raise-arm, wave, lower-arm.
// The hand rises to the side of the head, palm facing forward, waves 3 or 4 times
// (a side-to-side sway with a rotation about the forward axis) and comes back down.
ActionScript MakeWaveAction(const ActionContext& context) {
  ActionScript script;
  script.action = ActionKind::kWave;
  script.grasp = GraspKind::kWave;
  script.phases.push_back(PreshapePhase(context, HandConfiguration::kWave));

  const Eigen::Vector3d p_raise =
      context.p_W_shoulder + Eigen::Vector3d(0.14, -0.06, 0.10) + context.plan.waypoint_jitter[1];
  const Eigen::Matrix3d R = PalmRotation(Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitZ());

  PhaseSpec raise;
  raise.label = Phase::kRaiseArm;
  raise.arm.mode = ArmGoal::Mode::kAbsolute;
  raise.arm.pose = PoseAt(p_raise, R);
  raise.arm.duration = PhaseDuration(context, 1, 1.2);
  raise.position_tolerance_m = 0.025;
  raise.timeout = 3.5;
  script.phases.push_back(raise);

  PhaseSpec wave;
  wave.label = Phase::kWave;
  wave.arm.mode = ArmGoal::Mode::kHold;
  wave.arm.duration = PhaseDuration(context, 2, 2.0);
  wave.arm.oscillation_axis = Eigen::Vector3d::UnitY();
  wave.arm.oscillation_amplitude_m = 0.04 + 0.01 * context.plan.extra;
  wave.arm.oscillation_amplitude_rad = 0.0;
  wave.arm.oscillation_cycles = context.plan.extra < 0.5 ? 3 : 4;
  wave.position_tolerance_m = 0.03;
  wave.timeout = 4.0;
  script.phases.push_back(wave);

  PhaseSpec lower;
  lower.label = Phase::kLowerArm;
  lower.arm.mode = ArmGoal::Mode::kAbsolute;
  lower.arm.pose = ReadyPose(context);
  lower.arm.duration = PhaseDuration(context, 3, 1.2);
  lower.position_tolerance_m = 0.03;
  lower.timeout = 3.5;
  script.phases.push_back(lower);
  return script;
}

}  // namespace nicobench::sim
