#include "sim/control/wave_action.h"

#include <cmath>

namespace nicobench::sim {

// wave: preshape, raise-arm, wave, lower-arm.
// The hand rises in front of the shoulder to head height, palm facing left, sways from
// side to side 3 or 4 times and comes back down.
ActionScript MakeWaveAction(const ActionContext& context) {
  ActionScript script;
  script.action = ActionKind::kWave;
  script.grasp = GraspKind::kWave;
  script.phases.push_back(PreshapePhase(context, SynergyFor(HandConfiguration::kWave)));

  const Eigen::Vector3d p_raise =
      Eigen::Vector3d(0.30, -0.15, 0.82) + context.plan.waypoint_jitter[1];
  const Eigen::Matrix3d R = TiltedPalm(0.0);

  PhaseSpec raise;
  raise.label = Phase::kRaiseArm;
  raise.arm.mode = ArmGoal::Mode::kAbsolute;
  raise.arm.pose = PoseAt(p_raise, R);
  raise.arm.duration = PhaseDuration(context, 1, 1.2);
  raise.timeout = 2.8;
  script.phases.push_back(raise);

  PhaseSpec wave;
  wave.label = Phase::kWave;
  wave.arm.mode = ArmGoal::Mode::kHold;
  wave.arm.duration = PhaseDuration(context, 2, 2.0);
  wave.arm.oscillation_axis = Eigen::Vector3d::UnitY();
  wave.arm.oscillation_amplitude_m = 0.04 + 0.01 * context.plan.extra;
  wave.arm.oscillation_amplitude_rad = 0.0;
  wave.arm.oscillation_cycles = context.plan.extra < 0.5 ? 3 : 4;
  wave.timeout = 3.0;
  script.phases.push_back(wave);

  PhaseSpec lower;
  lower.label = Phase::kLowerArm;
  lower.arm.mode = ArmGoal::Mode::kAbsolute;
  lower.arm.pose = ReadyPose(context);
  lower.arm.duration = PhaseDuration(context, 3, 1.2);
  lower.timeout = 2.8;
  script.phases.push_back(lower);
  return script;
}

}  // namespace nicobench::sim
