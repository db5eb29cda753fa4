// Grasp planning for a resting object: where to put the palm TCP for a Power or a
// Precision grasp, and the arm angles that get it there. Used by the pick tests and
// available to the action state machines.
//
// The palm approaches from the robot's right and above, its normal tilted down by
// `palm_tilt` from horizontal (facing +y_W at 0 deg, straight down at 90 deg), fingers
// pointing forward; the rotation about the palm normal is left to the IK. Tilts are tried
// in the order of GraspOptions::tilts_deg until both the pre-grasp and the grasp poses are
// reachable.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "sim/control/hand_synergy.h"
#include "sim/control/ik.h"
#include "sim/model/robot_model.h"
#include "sim/world/objects.h"

namespace nicobench::sim {

enum class GraspType { kPower, kPrecision };

struct GraspOptions {
  std::vector<double> tilts_deg = {60.0, 45.0, 75.0, 30.0, 90.0, 15.0, 0.0};
  double pregrasp_distance_m = 0.05;  // back-off along the palm normal
  // and up by this plus the object's height (or half of it, or nothing, when the higher
  // approach is out of reach)
  double pregrasp_height_m = 0.04;
  double lift_height_m = 0.10;  // the lift pose is the grasp pose raised by this
};

struct GraspPlan {
  bool feasible = false;  // all three poses reachable
  GraspType type = GraspType::kPower;
  double tilt_deg = 0.0;
  Eigen::Isometry3d X_WT_pregrasp = Eigen::Isometry3d::Identity();  // palm TCP targets
  Eigen::Isometry3d X_WT_grasp = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WT_lift = Eigen::Isometry3d::Identity();
  ArmVector q_pregrasp = ArmVector::Zero();  // IK solutions (rad), chained warm starts
  ArmVector q_grasp = ArmVector::Zero();
  ArmVector q_lift = ArmVector::Zero();
  Synergy preshape;  // the open hand before closing
  Synergy closed;    // the commanded grasp (fingers stop on the object)
};

// The palm orientation the NICO arm reaches best over the table: fingers (x_T) forward,
// the palm normal (z_T) facing +y_W (the robot's left) and tilted down by `tilt_deg`
// about x_W (0: facing left, 90: facing down). The IK leaves the rotation about the
// normal free, so only the normal matters.
Eigen::Matrix3d TiltedPalm(double tilt_deg);

// The pinch of the precision posture (SynergyFor(kPrecision)) in the palm TCP frame [m],
// from the hand's forward kinematics: the thumb and index tips, the pinch point midway
// between them (where the two pads meet on the object) and the opposition axis, the unit
// vector from the thumb tip to the index tip (the palmar pinch's opposition runs between
// the thumb and index pads: Napier 1956, J Bone Joint Surg 38B:902; the opposition
// vector of Iberall 1997, IEEE Trans SMC-A 27:176).
struct PrecisionPinch {
  Eigen::Vector3d thumb_tip_T = Eigen::Vector3d::Zero();
  Eigen::Vector3d index_tip_T = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_T = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_T = Eigen::Vector3d::UnitX();
};
PrecisionPinch PrecisionPinchInPalm(const RobotModel& model);

// How far the thumb of the open hand (SynergyFor(kOpen)) stays from the palm's centre
// line [m]: the smallest lateral distance |y_T| from the palm TCP's x axis to the surface
// of a thumb segment (its joints and tip by forward kinematics, less the segments'
// capsule radius). An object centred on the palm and wider than twice this meets the
// thumb on the final approach along the palm normal.
double OpenHandThumbClearance(const RobotModel& model);

// The thumb rotation [deg] that lays the (uncurled) thumb in the palm plane: its joints
// then stand at one depth inside the palm's thickness, the capsules' surface 2.5 mm in
// front of the palm, behind the face of an object at its power grasp site (a test checks
// it by forward kinematics).
inline constexpr double kThumbInPalmPlaneDeg = 0.0;

// The power grasp's pre-shape for `object` (the power_aim mechanism): the open hand, with
// the thumb laid into the palm plane when the object is wider than twice
// OpenHandThumbClearance (the hand's aperture opens beyond the object's width on the
// reach, Jeannerod 1984, J Mot Behav 16:235; Marteniuk et al. 1990, Can J Psychol 44:491).
Synergy PowerPreshape(const RobotModel& model, const ObjectSpec& object);

// The precision grasp point of the original simulator (near the thumb tip of the
// precision posture), kept for the pinch_aim mechanism switched off.
inline const Eigen::Vector3d kOriginalPinchPointInPalm(0.043, -0.015, 0.030);

// Where the object's grasp site sits in the palm TCP frame for a grasp type (m): the
// object's centre in the palm's hollow for Power; for Precision the pinch point of
// PrecisionPinchInPalm(DefaultRobotModel()).
Eigen::Vector3d GraspPointInPalm(const ObjectSpec& object, GraspType type);

// Plans a grasp of `object` resting at X_WO, warm-starting the IK from q_start.
// feasible == false when no tilt works (the plan then holds the last attempt).
GraspPlan PlanGrasp(const RobotModel& model, const ObjectSpec& object,
                    const Eigen::Isometry3d& X_WO, GraspType type, const ArmVector& q_start,
                    const GraspOptions& options = {});

}  // namespace nicobench::sim
