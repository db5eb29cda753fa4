#include "sim/control/min_jerk.h"

#include <gtest/gtest.h>

#include <cmath>

namespace nicobench::sim {
namespace {

TEST(MinJerkTest, ProfileHasZeroVelocityAndAccelerationAtBothEnds) {
  EXPECT_DOUBLE_EQ(MinJerk(0.0), 0.0);
  EXPECT_DOUBLE_EQ(MinJerk(1.0), 1.0);
  EXPECT_DOUBLE_EQ(MinJerk(-0.5), 0.0);
  EXPECT_DOUBLE_EQ(MinJerk(1.5), 1.0);
  EXPECT_NEAR(MinJerk(0.5), 0.5, 1e-15);  // point-symmetric about the middle
  EXPECT_NEAR(MinJerk(0.3) + MinJerk(0.7), 1.0, 1e-15);
  const double h = 1e-4;
  EXPECT_NEAR(MinJerkRate(h), 0.0, 1e-6);
  EXPECT_NEAR(MinJerkRate(1.0 - h), 0.0, 1e-6);
  // Acceleration ~ (rate(h) - rate(0)) / h -> 0 too.
  EXPECT_NEAR(MinJerkRate(h) / h, 0.0, 1e-2);
  // Peak speed of the minimum-jerk profile is 15/8 at the middle.
  EXPECT_NEAR(MinJerkRate(0.5), 15.0 / 8.0, 1e-12);
}

TEST(MinJerkTest, RateMatchesFiniteDifferences) {
  for (double tau = 0.05; tau < 1.0; tau += 0.05) {
    const double h = 1e-6;
    const double numeric = (MinJerk(tau + h) - MinJerk(tau - h)) / (2 * h);
    EXPECT_NEAR(MinJerkRate(tau), numeric, 1e-7) << tau;
  }
}

TEST(MinJerkTest, PoseSegmentInterpolatesPositionAndOrientation) {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  a.translation() = Eigen::Vector3d(0.1, -0.2, 0.5);
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation() = Eigen::Vector3d(0.3, 0.0, 0.6);
  b.linear() = Eigen::AngleAxisd(1.2, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const MinJerkPose segment(a, b, 2.0);
  EXPECT_TRUE(segment.At(0.0).isApprox(a));
  EXPECT_TRUE(segment.At(2.0).isApprox(b));
  EXPECT_TRUE(segment.At(5.0).isApprox(b));
  EXPECT_FALSE(segment.Done(1.99));
  EXPECT_TRUE(segment.Done(2.0));
  // Halfway: midpoint, and half the rotation angle about the same axis.
  const Eigen::Isometry3d mid = segment.At(1.0);
  EXPECT_TRUE(mid.translation().isApprox(0.5 * (a.translation() + b.translation()), 1e-12));
  const Eigen::AngleAxisd half(mid.linear());
  EXPECT_NEAR(half.angle(), 0.6, 1e-12);
  EXPECT_TRUE(half.axis().isApprox(Eigen::Vector3d(1, 1, 0).normalized(), 1e-12));
  // Velocity = finite difference of the position.
  const double t = 0.7, h = 1e-6;
  const Eigen::Vector3d numeric =
      (segment.At(t + h).translation() - segment.At(t - h).translation()) / (2 * h);
  EXPECT_TRUE(segment.LinearVelocityAt(t).isApprox(numeric, 1e-6));
}

TEST(MinJerkTest, TakesTheShortWayRound) {
  Eigen::Isometry3d a = Eigen::Isometry3d::Identity();
  a.linear() = Eigen::AngleAxisd(3.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.linear() = Eigen::AngleAxisd(-3.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const MinJerkPose segment(a, b, 1.0);
  // 3 rad to -3 rad about z is 0.28 rad through pi, not 6 rad through 0.
  const Eigen::AngleAxisd mid(segment.At(0.5).linear());
  EXPECT_NEAR(std::abs(mid.angle()), M_PI, 1e-9);
}

TEST(MinJerkTest, ZeroDurationJumpsToTheEnd) {
  Eigen::Isometry3d b = Eigen::Isometry3d::Identity();
  b.translation().x() = 1.0;
  const MinJerkPose segment(Eigen::Isometry3d::Identity(), b, 0.0);
  EXPECT_TRUE(segment.At(0.0).isApprox(b));
  EXPECT_DOUBLE_EQ(MinJerkScalar(2.0, 5.0, 0.0, 0.0), 5.0);
  EXPECT_DOUBLE_EQ(MinJerkScalar(2.0, 5.0, 1.0, 0.5), 3.5);
}

}  // namespace
}  // namespace nicobench::sim
