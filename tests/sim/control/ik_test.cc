#include "sim/control/ik.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/random.h"
#include "sim/model/kinematics.h"
#include "sim/world/objects.h"

namespace nicobench::sim {
namespace {

ArmVector RandomArm(const RobotModel& model, Rng& rng) {
  ArmVector q;
  for (int i = 0; i < kNumArmJoints; ++i)
    q[i] = rng.Uniform(model.arm_lower()[i], model.arm_upper()[i]);
  return q;
}

// The table workspace: above the table top, in front of the robot.
bool InTableWorkspace(const Eigen::Vector3d& p) {
  const TableSpec& table = Table();
  return p.x() > 0.15 && p.x() < 0.45 && p.y() > -0.40 && p.y() < 0.10 &&
         p.z() > table.top_height_m + 0.01 && p.z() < table.top_height_m + 0.25;
}

struct Errors {
  double position = 0;
  double orientation = 0;
};

Errors Measure(const RobotModel& model, const ArmVector& q, const Eigen::Isometry3d& target) {
  const Eigen::Isometry3d X = TcpPose(model, q, FingerVector::Zero(), Tcp::kPalm);
  return {(X.translation() - target.translation()).norm(),
          RotationError(target.linear(), X.linear()).norm()};
}

// 1,000 seeded random reachable targets (FK of random in-limit configurations whose palm
// lies in the table workspace), solved from a warm start 0.3 rad away on every joint.
TEST(Ik, RoundTripOverOneThousandReachableTargets) {
  const RobotModel& model = DefaultRobotModel();
  int targets = 0, within = 0, honest = 0;
  for (std::uint64_t i = 0; targets < 1000; ++i) {
    Rng rng(2024, i);
    const ArmVector q_true = RandomArm(model, rng);
    const Eigen::Isometry3d target = TcpPose(model, q_true, FingerVector::Zero(), Tcp::kPalm);
    if (!InTableWorkspace(target.translation())) continue;
    ++targets;
    ArmVector q_start = q_true;
    for (int j = 0; j < kNumArmJoints; ++j) q_start[j] += rng.Uniform(-0.3, 0.3);
    const IkResult r = SolveIk(model, target, q_start);
    const Errors e = Measure(model, r.q, target);
    // The reported errors are the true ones, and the result is within the limits.
    EXPECT_NEAR(r.position_error_m, e.position, 1e-9);
    EXPECT_NEAR(r.orientation_error_rad, e.orientation, 1e-9);
    EXPECT_TRUE((r.q.array() >= model.arm_lower().array()).all());
    EXPECT_TRUE((r.q.array() <= model.arm_upper().array()).all());
    const bool good = e.position < 1e-3 && e.orientation < M_PI / 180.0;
    within += good;
    // Converged means good; a failure is reported as a failure.
    honest += (r.converged == (e.position < IkOptions{}.position_tolerance_m &&
                               e.orientation < IkOptions{}.orientation_tolerance_rad));
    if (r.converged) {
      EXPECT_TRUE(good);
    }
  }
  EXPECT_GE(within, 990) << "of 1000";
  EXPECT_EQ(honest, 1000);
}

TEST(Ik, FromAFixedStartMostTargetsConverge) {
  const RobotModel& model = DefaultRobotModel();
  ArmVector home;
  home << 0, 0.35, 0, -1.75, 0, 0.44;
  int targets = 0, converged = 0;
  for (std::uint64_t i = 0; targets < 300; ++i) {
    Rng rng(77, i);
    const Eigen::Isometry3d target =
        TcpPose(model, RandomArm(model, rng), FingerVector::Zero(), Tcp::kPalm);
    if (!InTableWorkspace(target.translation())) continue;
    ++targets;
    converged += SolveIk(model, target, home).converged;
  }
  EXPECT_GE(converged, 270) << "of 300";
}

TEST(Ik, UnreachableTargetIsReportedAsFailure) {
  const RobotModel& model = DefaultRobotModel();
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(1.5, -0.2, 0.7);
  const IkResult r = SolveIk(model, far, ArmVector::Zero());
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.position_error_m, 0.9);
  // Reachable position with an impossible orientation (palm facing the torso's back).
  Eigen::Isometry3d twisted = TcpPose(model, ArmVector::Zero(), FingerVector::Zero(), Tcp::kPalm);
  twisted.linear() = twisted.linear() * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX());
  const IkResult r2 = SolveIk(model, twisted, ArmVector::Zero());
  EXPECT_FALSE(r2.converged);
  EXPECT_GT(r2.orientation_error_rad, 0.1);
}

TEST(Ik, PositionOnlyAndFreeRotationModes) {
  const RobotModel& model = DefaultRobotModel();
  Rng rng(5, 0);
  ArmVector q_true;
  q_true << 0.1, 0.6, 0.1, -1.2, 0.3, 0.3;
  Eigen::Isometry3d target = TcpPose(model, q_true, FingerVector::Zero(), Tcp::kPalm);
  // Position only: any orientation, the position must match.
  Eigen::Isometry3d rotated = target;
  rotated.linear() = Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitY()) * target.linear();
  IkOptions position_only;
  position_only.orientation_weight = 0.0;
  const IkResult r = SolveIk(model, rotated, ArmVector::Zero(), position_only);
  EXPECT_TRUE(r.converged);
  EXPECT_LT(
      (TcpPose(model, r.q, FingerVector::Zero(), Tcp::kPalm).translation() - target.translation())
          .norm(),
      2e-4);
  // Free rotation about z: a target spun about its own z axis is still met on z.
  Eigen::Isometry3d spun = target;
  spun.linear() = target.linear() * Eigen::AngleAxisd(1.0, Eigen::Vector3d::UnitZ());
  IkOptions free_z;
  free_z.free_rotation_about_z = true;
  const IkResult r2 = SolveIk(model, spun, q_true + ArmVector::Constant(0.2), free_z);
  EXPECT_TRUE(r2.converged);
  const Eigen::Isometry3d X = TcpPose(model, r2.q, FingerVector::Zero(), Tcp::kPalm);
  EXPECT_GT(X.linear().col(2).dot(spun.linear().col(2)), std::cos(2e-3));
}

TEST(Ik, IsDeterministic) {
  const RobotModel& model = DefaultRobotModel();
  ArmVector q_true;
  q_true << -0.2, 0.9, -0.3, -0.8, 0.5, 0.2;
  const Eigen::Isometry3d target = TcpPose(model, q_true, FingerVector::Zero(), Tcp::kIndexTip);
  IkOptions options;
  options.tcp = Tcp::kIndexTip;
  const IkResult a = SolveIk(model, target, ArmVector::Zero(), options);
  const IkResult b = SolveIk(model, target, ArmVector::Zero(), options);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_TRUE(a.converged);
}

}  // namespace
}  // namespace nicobench::sim
