#include "sim/model/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/random.h"

namespace nicobench::sim {
namespace {

ArmVector RandomArm(const RobotModel& model, Rng& rng) {
  ArmVector q;
  for (int i = 0; i < kNumArmJoints; ++i)
    q[i] = rng.Uniform(model.arm_lower()[i], model.arm_upper()[i]);
  return q;
}

FingerVector RandomFingers(const RobotModel& model, Rng& rng) {
  FingerVector q;
  for (int i = 0; i < kNumFingerJoints; ++i) {
    q[i] = rng.Uniform(model.finger_lower()[i], model.finger_upper()[i]);
  }
  return q;
}

Eigen::Vector3d JointOrigin(const RobotModel& model, const std::vector<Eigen::Isometry3d>& X_WL,
                            const char* joint) {
  return X_WL[model.joints()[model.JointIndex(joint)].child_link].translation();
}

TEST(Kinematics, SegmentLengthsAtZeroMatchTheFacts) {
  const RobotModel& model = DefaultRobotModel();
  const auto X_WL = LinkPoses(model, ArmVector::Zero(), FingerVector::Zero());
  // shared/nico-kinematics.md: 0.049, 0.081, 0.176, 0.127, 0.074 m (to 1 mm).
  const char* chain[] = {"r_shoulder_z", "r_shoulder_y", "r_arm_x",
                         "r_elbow_y",    "r_wrist_z",    "r_wrist_x"};
  const double lengths[] = {0.049, 0.081, 0.176, 0.127, 0.074};
  for (int i = 0; i < 5; ++i) {
    const double d =
        (JointOrigin(model, X_WL, chain[i + 1]) - JointOrigin(model, X_WL, chain[i])).norm();
    EXPECT_NEAR(d, lengths[i], 1e-3) << chain[i] << " -> " << chain[i + 1];
  }
  // Finger bases about 0.04 m beyond wrist_x.
  const double finger_base =
      (JointOrigin(model, X_WL, "r_middle_1") - JointOrigin(model, X_WL, "r_wrist_x")).norm();
  EXPECT_NEAR(finger_base, 0.04, 3e-3);
  // The arm hangs straight down at q = 0: the upper arm and forearm point along -z.
  const Eigen::Vector3d upper =
      JointOrigin(model, X_WL, "r_elbow_y") - JointOrigin(model, X_WL, "r_arm_x");
  const Eigen::Vector3d fore =
      JointOrigin(model, X_WL, "r_wrist_z") - JointOrigin(model, X_WL, "r_elbow_y");
  EXPECT_GT(-upper.normalized().z(), 0.97);
  EXPECT_GT(-fore.normalized().z(), 0.99);
  // The shoulder joint sits where the facts put it in the torso frame (= W).
  EXPECT_TRUE(JointOrigin(model, X_WL, "r_shoulder_z")
                  .isApprox(Eigen::Vector3d(0.026783, -0.049912, 0.748809), 1e-9));
}

TEST(Kinematics, TcpPoseAgreesWithLinkPoses) {
  const RobotModel& model = DefaultRobotModel();
  Rng rng(11, 0);
  const ArmVector q = RandomArm(model, rng);
  const FingerVector f = RandomFingers(model, rng);
  const auto X_WL = LinkPoses(model, q, f);
  for (int t = 0; t < kNumTcps; ++t) {
    const Tcp tcp = static_cast<Tcp>(t);
    EXPECT_TRUE(TcpPose(model, q, f, tcp).isApprox(TcpPose(model, X_WL, tcp), 1e-12));
  }
  // The palm TCP frame is right-handed and its z axis points away from the palm's back.
  const Eigen::Isometry3d X_WT = TcpPose(model, q, f, Tcp::kPalm);
  EXPECT_NEAR(X_WT.linear().determinant(), 1.0, 1e-12);
}

TEST(Kinematics, JacobiansMatchFiniteDifferences) {
  const RobotModel& model = DefaultRobotModel();
  Rng rng(12, 0);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const ArmVector q = RandomArm(model, rng);
    const FingerVector f = RandomFingers(model, rng);
    for (int t = 0; t < kNumTcps; ++t) {
      const Tcp tcp = static_cast<Tcp>(t);
      const TcpJacobian J = ComputeTcpJacobian(model, q, f, tcp);
      for (int i = 0; i < kNumArmJoints; ++i) {
        ArmVector qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        const Eigen::Isometry3d Xp = TcpPose(model, qp, f, tcp), Xm = TcpPose(model, qm, f, tcp);
        const Eigen::Vector3d v = (Xp.translation() - Xm.translation()) / (2 * h);
        const Eigen::Vector3d w = RotationError(Xp.linear(), Xm.linear()) / (2 * h);
        EXPECT_LT((J.block<3, 1>(0, i) - v).norm(), 1e-6) << TcpName(tcp) << " joint " << i;
        EXPECT_LT((J.block<3, 1>(3, i) - w).norm(), 1e-6) << TcpName(tcp) << " joint " << i;
      }
    }
  }
}

TEST(Kinematics, FingerTipsDoNotDependOnOtherFingers) {
  const RobotModel& model = DefaultRobotModel();
  FingerVector f = FingerVector::Zero();
  const Eigen::Vector3d index = TcpPose(model, ArmVector::Zero(), f, Tcp::kIndexTip).translation();
  f.segment<3>(7).setConstant(0.5);  // middle finger closes
  EXPECT_TRUE(TcpPose(model, ArmVector::Zero(), f, Tcp::kIndexTip).translation().isApprox(index));
  EXPECT_FALSE(
      TcpPose(model, ArmVector::Zero(), f, Tcp::kMiddleTip)
          .translation()
          .isApprox(TcpPose(model, ArmVector::Zero(), FingerVector::Zero(), Tcp::kMiddleTip)
                        .translation()));
}

TEST(Kinematics, RotationErrorRoundTrips) {
  Rng rng(13, 0);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d axis =
        Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized();
    const double angle = rng.Uniform(0, 3.1);
    const Eigen::Matrix3d R0 =
        Eigen::AngleAxisd(rng.Uniform(-3, 3),
                          Eigen::Vector3d(rng.Normal(), rng.Normal(), rng.Normal()).normalized())
            .toRotationMatrix();
    const Eigen::Matrix3d R1 = Eigen::AngleAxisd(angle, axis) * R0;
    EXPECT_TRUE(RotationError(R1, R0).isApprox(axis * angle, 1e-9));
  }
}

}  // namespace
}  // namespace nicobench::sim
