// Forward kinematics and geometric Jacobians of the NICO model (Eigen, no ODE).
//
// Naming: X_WL is the pose of link frame L in the world frame W (p_W = X_WL * p_L);
// the root link `torso` is W. All functions are pure and allocation-free apart from the
// returned vector of LinkPoses, so they are safe to call concurrently on a shared model.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "sim/model/robot_model.h"

namespace nicobench::sim {

// Spatial Jacobian of a TCP w.r.t. the 6 arm joints (controller order):
// rows 0..2 map dq (rad/s) to the linear velocity of the TCP origin in W (m/s),
// rows 3..5 to the angular velocity of the TCP frame in W (rad/s).
using TcpJacobian = Eigen::Matrix<double, 6, kNumArmJoints>;

// World poses of every link (index = link index of the model) for arm angles q_arm (6,
// rad, controller order) and finger angles q_finger (13, rad, vocabulary order).
// `X_WL` is resized to model.num_links(); reusing the same vector avoids allocation.
void ComputeLinkPoses(const RobotModel& model, const ArmVector& q_arm, const FingerVector& q_finger,
                      std::vector<Eigen::Isometry3d>* X_WL);
std::vector<Eigen::Isometry3d> LinkPoses(const RobotModel& model, const ArmVector& q_arm,
                                         const FingerVector& q_finger);

// Pose X_WT of a TCP, from precomputed link poses (as returned by LinkPoses).
Eigen::Isometry3d TcpPose(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_WL,
                          Tcp tcp);
// Pose X_WT of a TCP for the given joint angles.
Eigen::Isometry3d TcpPose(const RobotModel& model, const ArmVector& q_arm,
                          const FingerVector& q_finger, Tcp tcp);

// Geometric Jacobian of `tcp` w.r.t. the arm joints (finger joints held at q_finger).
TcpJacobian ComputeTcpJacobian(const RobotModel& model, const ArmVector& q_arm,
                               const FingerVector& q_finger, Tcp tcp);
// Same, also returning the TCP pose (one FK pass for both; used by IK).
TcpJacobian ComputeTcpJacobian(const RobotModel& model, const ArmVector& q_arm,
                               const FingerVector& q_finger, Tcp tcp, Eigen::Isometry3d* X_WT);

// Rotation error as a world-frame rotation vector (axis * angle, |.| <= pi) that takes
// R_current to R_target: R_target = AngleAxis(e) * R_current.
Eigen::Vector3d RotationError(const Eigen::Matrix3d& R_target, const Eigen::Matrix3d& R_current);

}  // namespace nicobench::sim
