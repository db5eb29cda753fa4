// Inverse kinematics of the NICO right arm: a Cartesian target pose of a TCP to the 6 arm
// joint angles, by damped least squares (Levenberg-Marquardt) inside the joint limits,
// warm-started from the caller's configuration. The paper used a learned IK network;
// exact numeric IK replaces it.
//
// The 6-joint arm has narrow wrist limits (r_wrist_x 0..50 deg), so many poses are not
// reachable: the solver reports `converged = false` and the errors of the best pose it
// found, never a wrong pose marked as converged.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "sim/model/robot_model.h"

namespace nicobench::sim {

struct IkOptions {
  Tcp tcp = Tcp::kPalm;
  // Finger angles (rad) used for finger-tip TCPs (the arm Jacobian depends on them).
  FingerVector q_finger = FingerVector::Zero();
  // Success thresholds on the final pose.
  double position_tolerance_m = 2e-4;
  double orientation_tolerance_rad = 2e-3;
  // Weight of the orientation error against the position error (m per rad). 0 solves
  // for position only (orientation is then ignored for success); values < 1 let
  // position win when both cannot be met (position priority).
  double orientation_weight = 0.3;
  // When true only the direction of the TCP's z axis is constrained (for the palm: the
  // palm normal), and the rotation about it is free: a grasp of a round object does not
  // care about it, and far more targets become reachable. orientation_error_rad is then
  // the angle between the target and the achieved z axes.
  bool free_rotation_about_z = false;
  int max_iterations = 100;
  // Initial Levenberg-Marquardt damping (adapted during the solve).
  double damping = 1e-3;
  // Extra deterministic restarts from fixed spread configurations when the warm start
  // gets stuck (for example at a joint limit). 0 = warm start only.
  int restarts = 6;
};

struct IkResult {
  bool converged = false;
  ArmVector q = ArmVector::Zero();     // rad, within the arm limits; best found if !converged
  double position_error_m = 0.0;       // |p_target - p(q)|
  double orientation_error_rad = 0.0;  // angle of R_target R(q)^T
  int iterations = 0;                  // total over all attempts
};

// Solves for the arm angles that put `tcp` at X_WT_target.
// @pre q_start finite (it is clamped into the limits first).
// Deterministic: depends only on its arguments.
IkResult SolveIk(const RobotModel& model, const Eigen::Isometry3d& X_WT_target,
                 const ArmVector& q_start, const IkOptions& options = {});

}  // namespace nicobench::sim
