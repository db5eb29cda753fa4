#include "sim/model/kinematics.h"

#include <cmath>

namespace nicobench::sim {
namespace {

double JointAngle(const Joint& joint, const ArmVector& q_arm, const FingerVector& q_finger) {
  if (joint.arm_index >= 0) return q_arm[joint.arm_index];
  if (joint.finger_index >= 0) return q_finger[joint.finger_index];
  return 0.0;  // fixed joints, and revolute joints the controller does not drive
}

}  // namespace

void ComputeLinkPoses(const RobotModel& model, const ArmVector& q_arm, const FingerVector& q_finger,
                      std::vector<Eigen::Isometry3d>* X_WL) {
  X_WL->resize(model.num_links());
  (*X_WL)[0] = Eigen::Isometry3d::Identity();
  // Joints are in topological order, so the parent pose is always ready.
  for (const Joint& joint : model.joints()) {
    Eigen::Isometry3d X_WC = (*X_WL)[joint.parent_link] * joint.X_PJ;
    if (joint.type == JointType::kRevolute) {
      X_WC.rotate(Eigen::AngleAxisd(JointAngle(joint, q_arm, q_finger), joint.axis));
    }
    (*X_WL)[joint.child_link] = X_WC;
  }
}

std::vector<Eigen::Isometry3d> LinkPoses(const RobotModel& model, const ArmVector& q_arm,
                                         const FingerVector& q_finger) {
  std::vector<Eigen::Isometry3d> X_WL;
  ComputeLinkPoses(model, q_arm, q_finger, &X_WL);
  return X_WL;
}

Eigen::Isometry3d TcpPose(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_WL,
                          Tcp tcp) {
  const TcpFrame& frame = model.tcp(tcp);
  return X_WL[frame.link] * frame.X_LT;
}

Eigen::Isometry3d TcpPose(const RobotModel& model, const ArmVector& q_arm,
                          const FingerVector& q_finger, Tcp tcp) {
  // Only the chain from the root to the TCP link matters, but the full pass is cheap
  // (20 links) and keeps one code path.
  thread_local std::vector<Eigen::Isometry3d> X_WL;
  ComputeLinkPoses(model, q_arm, q_finger, &X_WL);
  return TcpPose(model, X_WL, tcp);
}

TcpJacobian ComputeTcpJacobian(const RobotModel& model, const ArmVector& q_arm,
                               const FingerVector& q_finger, Tcp tcp, Eigen::Isometry3d* X_WT) {
  thread_local std::vector<Eigen::Isometry3d> X_WL;
  ComputeLinkPoses(model, q_arm, q_finger, &X_WL);
  const Eigen::Isometry3d X = TcpPose(model, X_WL, tcp);
  if (X_WT != nullptr) *X_WT = X;
  const Eigen::Vector3d p_WT = X.translation();
  TcpJacobian J = TcpJacobian::Zero();
  // Walk from the TCP link to the root; only arm joints contribute columns.
  int link = model.tcp(tcp).link;
  while (model.links()[link].parent_joint >= 0) {
    const Joint& joint = model.joints()[model.links()[link].parent_joint];
    if (joint.arm_index >= 0) {
      // The child frame is the joint frame rotated about the axis, so the axis is the
      // same in both; the child origin lies on the axis.
      const Eigen::Isometry3d& X_WC = X_WL[joint.child_link];
      const Eigen::Vector3d a_W = X_WC.linear() * joint.axis;
      J.block<3, 1>(0, joint.arm_index) = a_W.cross(p_WT - X_WC.translation());
      J.block<3, 1>(3, joint.arm_index) = a_W;
    }
    link = joint.parent_link;
  }
  return J;
}

TcpJacobian ComputeTcpJacobian(const RobotModel& model, const ArmVector& q_arm,
                               const FingerVector& q_finger, Tcp tcp) {
  return ComputeTcpJacobian(model, q_arm, q_finger, tcp, nullptr);
}

Eigen::Vector3d RotationError(const Eigen::Matrix3d& R_target, const Eigen::Matrix3d& R_current) {
  const Eigen::AngleAxisd delta(R_target * R_current.transpose());
  double angle = delta.angle();
  Eigen::Vector3d axis = delta.axis();
  if (angle > M_PI) {
    angle = 2 * M_PI - angle;
    axis = -axis;
  }
  return axis * angle;
}

}  // namespace nicobench::sim
