// Minimum-jerk trajectories (Flash & Hogan 1985): the smooth point-to-point profile the
// actions use for every arm and hand motion.
//
// The normalised profile s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 rises from 0 to 1 over
// tau in [0, 1] with zero velocity and acceleration at both ends. A Cartesian segment moves
// the position along the straight line and the orientation along the shortest rotation
// (slerp), both timed by s(t / duration).
#pragma once

#include <Eigen/Geometry>

namespace nicobench::sim {

// s(tau), clamped: 0 for tau <= 0, 1 for tau >= 1.
double MinJerk(double tau);
// ds/dtau (zero outside (0, 1)).
double MinJerkRate(double tau);

// One minimum-jerk segment between two poses of a tool point in the world frame.
class MinJerkPose {
 public:
  MinJerkPose() = default;
  // @pre duration >= 0 (0 jumps to X_W_end at once).
  MinJerkPose(const Eigen::Isometry3d& X_W_start, const Eigen::Isometry3d& X_W_end,
              double duration);

  // The pose t seconds after the start (t is clamped to [0, duration]).
  Eigen::Isometry3d At(double t) const;
  // Linear velocity [m/s] of the position at time t.
  Eigen::Vector3d LinearVelocityAt(double t) const;
  // True when t >= duration.
  bool Done(double t) const { return t >= duration_; }

  double duration() const { return duration_; }
  const Eigen::Isometry3d& start() const { return X_W_start_; }
  const Eigen::Isometry3d& end() const { return X_W_end_; }

 private:
  Eigen::Isometry3d X_W_start_ = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_W_end_ = Eigen::Isometry3d::Identity();
  Eigen::Quaterniond q_start_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond q_end_ = Eigen::Quaterniond::Identity();
  double duration_ = 0.0;
};

// Minimum-jerk interpolation of a scalar from a to b over [0, duration].
double MinJerkScalar(double a, double b, double duration, double t);

}  // namespace nicobench::sim
