#include "sim/world/grasp.h"

#include <cmath>

namespace nicobench::sim {

Eigen::Matrix3d TiltedPalm(double tilt_deg) {
  Eigen::Matrix3d R0;
  R0.col(0) = Eigen::Vector3d::UnitX();
  R0.col(2) = Eigen::Vector3d::UnitY();
  R0.col(1) = R0.col(2).cross(R0.col(0));
  return Eigen::AngleAxisd(-tilt_deg * M_PI / 180.0, Eigen::Vector3d::UnitX()) * R0;
}

Eigen::Vector3d GraspPointInPalm(const ObjectSpec& object, GraspType type) {
  if (type == GraspType::kPrecision) {
    // The pinch point of SynergyFor(kPrecision) (thumb and index tips meet there).
    return Eigen::Vector3d(0.043, -0.015, 0.030);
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
    // Pre-shape: thumb already opposed, index open, the other fingers curled away.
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
    plan.X_WT_lift = plan.X_WT_grasp;
    plan.X_WT_lift.translation().z() += options.lift_height_m;
    // Solve the grasp first (it matters most), then the approach and the lift from it,
    // so the three configurations lie on one branch.
    const IkResult grasp = SolveIk(model, plan.X_WT_grasp, q_start, ik);
    if (!grasp.converged) continue;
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
