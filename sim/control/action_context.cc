#include "sim/control/action_context.h"

#include <cmath>
#include <numbers>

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

Eigen::Isometry3d GraspPose(const ActionContext& context) {
  const ObjectSpec& object = *context.object;
  const Eigen::Vector3d p_WO = context.X_WO.translation();
  Eigen::Vector3d fingers = ReachDirection(context, p_WO);
  // Boxes and irregular shapes are gripped across faces: turn the fingers to the object
  // axis (its yaw + k * 90 deg) nearest to the reach direction.
  if (object.shape_class == ShapeClass::kCube || object.shape_class == ShapeClass::kIrregular) {
    const Eigen::Vector3d x_O = context.X_WO.linear().col(0);
    const double yaw_object = std::atan2(x_O.y(), x_O.x());
    const double yaw_reach = std::atan2(fingers.y(), fingers.x());
    const double quarter = 0.5 * std::numbers::pi;
    const double k = std::round((yaw_reach - yaw_object) / quarter);
    const double yaw = yaw_object + k * quarter;
    fingers = Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0);
  }
  const bool power = context.plan.grasp == GraspKind::kPower;
  const double above_centre = 0.5 * object.height_m + (power ? 0.005 : 0.02);
  Eigen::Vector3d p = p_WO + Eigen::Vector3d(0.0, 0.0, above_centre);
  return PoseAt(p, PalmRotation(-Eigen::Vector3d::UnitZ(), fingers));
}

Eigen::Isometry3d ReadyPose(const ActionContext& context) {
  Eigen::Isometry3d X = context.X_WT_home;
  X.translation() += Eigen::Vector3d(0.03, 0.0, 0.05) + context.plan.waypoint_jitter[0];
  return X;
}

PhaseSpec PreshapePhase(const ActionContext& context, HandConfiguration hand) {
  PhaseSpec phase;
  phase.label = Phase::kPreshape;
  phase.arm.mode = ArmGoal::Mode::kAbsolute;
  phase.arm.pose = ReadyPose(context);
  phase.arm.duration = PhaseDuration(context, 0, 0.7);
  phase.hand.keep = false;
  phase.hand.target = SynergyFor(hand);
  phase.hand.duration = PhaseDuration(context, 0, 0.6);
  phase.exit = ExitCondition::kMotionDone;
  phase.position_tolerance_m = 0.03;
  phase.timeout = 3.0;
  return phase;
}

void AppendReachAndGrasp(const ActionContext& context, ActionScript* script) {
  const Eigen::Isometry3d X_WG = GraspPose(context);

  PhaseSpec reach;
  reach.label = Phase::kMoveToGrasp;
  reach.arm.mode = ArmGoal::Mode::kAbsolute;
  reach.arm.pose = X_WG;
  reach.arm.pose.translation() +=
      0.3 * context.plan.waypoint_jitter[1].cwiseProduct(Eigen::Vector3d(1.0, 1.0, 0.0));
  reach.arm.duration = PhaseDuration(context, 1, 1.2);
  reach.arm.arc_height_m = 0.06 + 2.0 * std::abs(context.plan.waypoint_jitter[1].z());
  reach.exit = ExitCondition::kMotionDone;
  reach.position_tolerance_m = 0.015;
  reach.hold = 0.05;
  reach.timeout = 4.0;
  script->phases.push_back(reach);

  PhaseSpec closing;
  closing.label = Phase::kClosing;
  closing.hand.keep = false;
  closing.hand.target = SynergyFor(HandConfigurationFor(context.plan.grasp));
  closing.hand.duration = PhaseDuration(context, 2, 0.6);
  closing.exit = ExitCondition::kGraspClosed;
  closing.hold = 0.15;
  closing.timeout = 2.0;
  script->phases.push_back(closing);
}

double CarryDistance(const ActionContext& context) {
  return context.object->bounding_radius_m + 0.06;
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
