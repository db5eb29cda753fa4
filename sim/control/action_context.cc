#include "sim/control/action_context.h"

#include <cmath>

#include "core/common/check.h"
#include "sim/control/eat_action.h"
#include "sim/control/pick_action.h"
#include "sim/control/place_action.h"
#include "sim/control/point_action.h"
#include "sim/control/push_action.h"
#include "sim/control/tap_action.h"
#include "sim/control/wave_action.h"

namespace nicobench::sim {

double PhaseDuration(const ActionContext& context, int position, double base_s) {
  NB_DEMAND(position >= 0 && position < kMaxPhases);
  return base_s * context.plan.tempo * context.plan.phase_factor[position];
}

Eigen::Matrix3d PalmRotation(const Eigen::Vector3d& normal_W, const Eigen::Vector3d& fingers_W) {
  const Eigen::Vector3d z = normal_W.normalized();
  Eigen::Vector3d x = fingers_W - fingers_W.dot(z) * z;
  NB_DEMAND(x.norm() > 1e-9);
  x.normalize();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

Eigen::Vector3d ReachDirection(const ActionContext& context, const Eigen::Vector3d& p_W) {
  Eigen::Vector3d d = p_W - context.p_W_shoulder;
  d.z() = 0.0;
  if (d.norm() < 1e-6) return Eigen::Vector3d::UnitX();
  return d.normalized();
}

Eigen::Isometry3d PoseAt(const Eigen::Vector3d& p_W, const Eigen::Matrix3d& R_W) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p_W;
  X.linear() = R_W;
  return X;
}

GraspType GraspTypeOf(GraspKind grasp) {
  return grasp == GraspKind::kPrecision ? GraspType::kPrecision : GraspType::kPower;
}

Synergy GraspClosed(GraspKind grasp, const PinchAimOptions& pinch_aim) {
  Synergy closed = SynergyFor(HandConfigurationFor(grasp));
  if (grasp != GraspKind::kPrecision) return closed;
  if (pinch_aim.enabled) return WithEnslavedFingers(closed, pinch_aim.finger_coupling);
  // The original precision posture curled the other fingers (see SynergyFor).
  closed.finger_closure = 55.0;
  return closed;
}

Synergy GraspPreshape(GraspKind grasp, const PinchAimOptions& pinch_aim) {
  if (grasp == GraspKind::kPrecision) {
    const Synergy closed = GraspClosed(grasp, pinch_aim);
    const Synergy preshape{closed.thumb_rotation, 0.0, 0.0, closed.finger_closure};
    return pinch_aim.enabled ? WithEnslavedFingers(preshape, pinch_aim.finger_coupling)
                             : preshape;
  }
  return SynergyFor(HandConfiguration::kOpen);
}

Eigen::Isometry3d GraspPoseAtTilt(const ActionContext& context, double tilt_deg) {
  return GraspPoseFor(context, TiltedPalm(tilt_deg));
}

Eigen::Vector3d GraspSiteInPalm(const ActionContext& context) {
  const GraspType type = GraspTypeOf(context.plan.grasp);
  return type == GraspType::kPrecision && !context.pinch_aim.enabled
             ? kOriginalPinchPointInPalm
             : GraspPointInPalm(*context.object, type);
}

Eigen::Isometry3d GraspPoseFor(const ActionContext& context, const Eigen::Matrix3d& R) {
  return PoseAt(context.X_WO.translation() - R * GraspSiteInPalm(context), R);
}

Eigen::Isometry3d PregraspPose(const Eigen::Isometry3d& X_WT_grasp) {
  Eigen::Isometry3d X = X_WT_grasp;
  X.translation() -= kPregraspDistanceM * X_WT_grasp.linear().col(2);
  return X;
}

Eigen::Isometry3d ReadyPose(const ActionContext& context) {
  Eigen::Isometry3d X = context.X_WT_home;
  X.translation() += Eigen::Vector3d(0.02, 0.0, -0.04) + context.plan.waypoint_jitter[0];
  return X;
}

PhaseSpec PreshapePhase(const ActionContext& context, const Synergy& hand) {
  PhaseSpec phase;
  phase.label = Phase::kPreshape;
  phase.arm.mode = ArmGoal::Mode::kAbsolute;
  phase.arm.pose = ReadyPose(context);
  phase.arm.duration = PhaseDuration(context, 0, 0.7);
  phase.hand.keep = false;
  phase.hand.target = hand;
  phase.hand.duration = PhaseDuration(context, 0, 0.6);
  phase.exit = ExitCondition::kMotionDone;
  phase.timeout = 3.0;
  return phase;
}

void AppendReachAndGrasp(const ActionContext& context, ActionScript* script) {
  // Over the pre-grasp (approach along the palm normal), then in to the grasp.
  PhaseSpec reach;
  reach.label = Phase::kMoveToGrasp;
  reach.arm.mode = ArmGoal::Mode::kAbsolute;
  reach.arm.pose = context.X_WT_grasp;
  reach.arm.has_via = true;
  reach.arm.via = context.X_WT_pregrasp;
  reach.arm.via.translation() += 0.5 * context.plan.waypoint_jitter[1];
  reach.arm.via_fraction = 0.6;
  reach.arm.duration = PhaseDuration(context, 1, 1.2);
  reach.arm.arc_height_m = 0.03 + 2.0 * std::abs(context.plan.waypoint_jitter[1].z());
  reach.exit = ExitCondition::kMotionDone;
  reach.hold = 0.05;
  reach.timeout = 3.0;
  reach.arm.fixed_spin = context.grasp_fixed_spin;
  // A pinch aims its pinch point, not the palm, at the grasp site: the point lies ~4 cm
  // from the palm centre, so the free spin of the palm about its normal would move it.
  if (context.plan.grasp == GraspKind::kPrecision && context.pinch_aim.enabled) {
    reach.arm.aim_point_T = GraspPointInPalm(*context.object, GraspType::kPrecision);
  }
  // The power grasp's site lies 28 mm along the fingers from the palm centre: a spin of
  // 25 deg, which the IK may choose, moved the object 12 mm towards the thumb, whose open
  // pose then landed on the object's face on the approach.
  if (context.plan.grasp == GraspKind::kPower && context.power_aim) {
    reach.arm.aim_point_T = GraspPointInPalm(*context.object, GraspType::kPower);
  }
  script->phases.push_back(reach);

  PhaseSpec closing;
  closing.label = Phase::kClosing;
  closing.hand.keep = false;
  closing.hand.target = context.grasp_closed;
  closing.hand.duration = PhaseDuration(context, 2, 0.6);
  closing.exit = ExitCondition::kGraspClosed;
  closing.hold = 0.15;
  closing.timeout = 2.0;
  script->phases.push_back(closing);
}

double CarryDistance(const ActionContext& context) {
  return context.object->bounding_radius_m + 0.06;
}

void ApplySynergyTiming(const SynergyTimingOptions& options, const TrialPlan& plan,
                        ActionScript* script) {
  if (!options.enabled) return;
  for (PhaseSpec& phase : script->phases) {
    if (phase.hand.keep) continue;
    HandMotion motion = HandMotion::kOther;
    if (phase.label == Phase::kPreshape) {
      motion = HandMotion::kPreshape;
      // The thumb's opposition belongs to the closing, which it leads: during the reach
      // the thumb stays abducted, so the grip aperture is wider than the object (the
      // maximum grip aperture exceeds the object's width, Jeannerod 1984) and the thumb
      // does not sweep a small or tall object over on the final approach.
      if (plan.grasp == GraspKind::kPrecision) {
        phase.hand.target.thumb_rotation = SynergyFor(HandConfiguration::kOpen).thumb_rotation;
      }
    } else if (phase.label == Phase::kClosing) {
      motion = plan.grasp == GraspKind::kPrecision ? HandMotion::kPrecisionClosing
                                                   : HandMotion::kPowerClosing;
      phase.hand.stop_on_contact = options.stop_on_contact;
      phase.hand.contact_squeeze_deg = options.contact_squeeze_deg;
    }
    phase.hand.timing = ChannelTimingFor(options, motion, plan.trial_seed, plan.trial);
  }
}

ActionScript MakeAction(const ActionContext& context) {
  NB_DEMAND(context.object != nullptr);
  switch (context.plan.action) {
    case ActionKind::kPick:
      return MakePickAction(context);
    case ActionKind::kEat:
      return MakeEatAction(context);
    case ActionKind::kPlace:
      return MakePlaceAction(context);
    case ActionKind::kPush:
      return MakePushAction(context);
    case ActionKind::kTap:
      return MakeTapAction(context);
    case ActionKind::kPoint:
      return MakePointAction(context);
    case ActionKind::kWave:
      return MakeWaveAction(context);
  }
  NB_DEMAND(false);
  return {};
}

}  // namespace nicobench::sim
