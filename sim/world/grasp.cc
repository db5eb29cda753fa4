#include "sim/world/grasp.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/control/action.h"
#include "sim/model/kinematics.h"

namespace nicobench::sim {

Eigen::Matrix3d TiltedPalm(double tilt_deg) {
  Eigen::Matrix3d R0;
  R0.col(0) = Eigen::Vector3d::UnitX();
  R0.col(2) = Eigen::Vector3d::UnitY();
  R0.col(1) = R0.col(2).cross(R0.col(0));
  return Eigen::AngleAxisd(-tilt_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()) * R0;
}

PrecisionPinch PrecisionPinchInPalm(const RobotModel& model) {
  const FingerVector q_finger = FingerTargets(SynergyFor(HandConfiguration::kPrecision));
  const std::vector<Eigen::Isometry3d> X_WL = LinkPoses(model, ArmVector::Zero(), q_finger);
  const Eigen::Isometry3d X_TW = TcpPose(model, X_WL, Tcp::kPalm).inverse();
  PrecisionPinch pinch;
  pinch.thumb_tip_T = X_TW * TcpPose(model, X_WL, Tcp::kThumbTip).translation();
  pinch.index_tip_T = X_TW * TcpPose(model, X_WL, Tcp::kIndexTip).translation();
  pinch.point_T = 0.5 * (pinch.thumb_tip_T + pinch.index_tip_T);
  pinch.axis_T = (pinch.index_tip_T - pinch.thumb_tip_T).normalized();
  return pinch;
}

double OpenHandThumbClearance(const RobotModel& model) {
  const FingerVector q_finger = FingerTargets(SynergyFor(HandConfiguration::kOpen));
  const std::vector<Eigen::Isometry3d> X_WL = LinkPoses(model, ArmVector::Zero(), q_finger);
  const Eigen::Isometry3d X_TW = TcpPose(model, X_WL, Tcp::kPalm).inverse();
  double clearance = std::numeric_limits<double>::infinity();
  double radius = 0.0;
  for (const char* name :
       {"r_thumb_base", "r_thumb_proximal", "r_thumb_middle", "r_thumb_distal"}) {
    const int link = model.LinkIndex(name);
    for (const CollisionPrimitive& c : model.links()[static_cast<std::size_t>(link)].collisions) {
      radius = std::max(radius, c.size.x());
    }
    clearance = std::min(clearance,
                         std::abs((X_TW * X_WL[static_cast<std::size_t>(link)].translation()).y()));
  }
  clearance = std::min(clearance,
                       std::abs((X_TW * TcpPose(model, X_WL, Tcp::kThumbTip).translation()).y()));
  return clearance - radius;
}

Synergy PowerPreshape(const RobotModel& model, const ObjectSpec& object) {
  Synergy preshape = SynergyFor(HandConfiguration::kOpen);
  if (0.5 * object.grasp_width_m > OpenHandThumbClearance(model))
    preshape.thumb_rotation = kThumbInPalmPlaneDeg;
  return preshape;
}

Eigen::Vector3d GraspPointInPalm(const ObjectSpec& object, GraspType type) {
  if (type == GraspType::kPrecision) {
    static const Eigen::Vector3d point_T = PrecisionPinchInPalm(DefaultRobotModel()).point_T;
    return point_T;
  }
  // In front of the palm, centred between the finger bases and the palm centre.
  return Eigen::Vector3d(0.028, 0.0, 0.5 * object.grasp_width_m + 0.004);
}

GraspPlan PlanGrasp(const RobotModel& model, const ObjectSpec& object,
                    const Eigen::Isometry3d& X_WO, GraspType type, const ArmVector& q_start,
                    const GraspOptions& options) {
  GraspPlan plan;
  plan.type = type;
  // Power pre-shape: open, with the thumb in the palm plane so it clears the object.
  plan.preshape = Synergy{0.0, 0.0, 0.0, 0.0};
  plan.closed = SynergyFor(type == GraspType::kPower ? HandConfiguration::kPower
                                                     : HandConfiguration::kPrecision);
  if (type == GraspType::kPrecision) {
    // Pre-shape: thumb already opposed, index open, the other fingers as in the pinch.
    plan.preshape = Synergy{plan.closed.thumb_rotation, 0.0, 0.0, plan.closed.finger_closure};
  }
  IkOptions ik;
  ik.free_rotation_about_z = true;
  const Eigen::Vector3d p_T_object = GraspPointInPalm(object, type);
  for (double tilt : options.tilts_deg) {
    const Eigen::Matrix3d R = TiltedPalm(tilt);
    plan.tilt_deg = tilt;
    plan.X_WT_grasp.linear() = R;
    Eigen::Vector3d p_W_object = X_WO.translation();
    if (type == GraspType::kPrecision) {
      p_W_object += X_WO.linear().col(2) * object.precision_grasp_height_m;
    }
    plan.X_WT_grasp.translation() = p_W_object - R * p_T_object;
    // Solve the grasp first (it matters most), then the approach and the lift from it,
    // so the three configurations lie on one branch.
    IkResult grasp = SolveIk(model, plan.X_WT_grasp, q_start, ik);
    if (!grasp.converged) continue;
    if (type == GraspType::kPrecision) {
      // The pinch point, not the palm, goes to the grasp site: move the palm goal for
      // the spin about the normal that the IK chose (it leaves the spin free), twice.
      const Eigen::Vector3d p_W_site = p_W_object;
      for (int pass = 0; pass < 2 && grasp.converged; ++pass) {
        const Eigen::Matrix3d R_ik = TcpPose(model, grasp.q, FingerVector::Zero(), Tcp::kPalm).linear();
        plan.X_WT_grasp.translation() =
            p_W_site - R * p_T_object + SpinCorrection(R, R_ik, p_T_object);
        grasp = SolveIk(model, plan.X_WT_grasp, grasp.q, ik);
      }
      if (!grasp.converged) continue;
    }
    plan.X_WT_lift = plan.X_WT_grasp;
    plan.X_WT_lift.translation().z() += options.lift_height_m;
    const IkResult lift = SolveIk(model, plan.X_WT_lift, grasp.q, ik);
    plan.q_grasp = grasp.q;
    plan.q_lift = lift.q;
    if (!lift.converged) continue;
    // The approach comes from above the object when reachable, else from lower.
    for (double height_fraction : {1.0, 0.5, 0.0}) {
      plan.X_WT_pregrasp = plan.X_WT_grasp;
      plan.X_WT_pregrasp.translation() -= options.pregrasp_distance_m * R.col(2);
      plan.X_WT_pregrasp.translation().z() +=
          options.pregrasp_height_m + height_fraction * object.height_m;
      const IkResult pre = SolveIk(model, plan.X_WT_pregrasp, grasp.q, ik);
      plan.q_pregrasp = pre.q;
      if (pre.converged) {
        plan.feasible = true;
        return plan;
      }
    }
  }
  return plan;
}

}  // namespace nicobench::sim
