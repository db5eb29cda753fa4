#include "sim/control/min_jerk.h"

#include "core/common/check.h"

namespace nicobench::sim {

double MinJerk(double tau) {
  if (tau <= 0.0) return 0.0;
  if (tau >= 1.0) return 1.0;
  const double tau3 = tau * tau * tau;
  return tau3 * (10.0 + tau * (-15.0 + 6.0 * tau));
}

double MinJerkRate(double tau) {
  if (tau <= 0.0 || tau >= 1.0) return 0.0;
  const double tau2 = tau * tau;
  return tau2 * (30.0 + tau * (-60.0 + 30.0 * tau));
}

MinJerkPose::MinJerkPose(const Eigen::Isometry3d& X_W_start, const Eigen::Isometry3d& X_W_end,
                         double duration)
    : X_W_start_(X_W_start),
      X_W_end_(X_W_end),
      q_start_(X_W_start.rotation()),
      q_end_(X_W_end.rotation()),
      duration_(duration) {
  NB_DEMAND(duration >= 0.0);
  // Take the short way round: q and -q are the same rotation.
  if (q_start_.dot(q_end_) < 0.0) q_end_.coeffs() = -q_end_.coeffs();
}

Eigen::Isometry3d MinJerkPose::At(double t) const {
  if (duration_ <= 0.0 || t >= duration_) return X_W_end_;
  if (t <= 0.0) return X_W_start_;
  const double s = MinJerk(t / duration_);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() =
      X_W_start_.translation() + s * (X_W_end_.translation() - X_W_start_.translation());
  X.linear() = q_start_.slerp(s, q_end_).toRotationMatrix();
  return X;
}

Eigen::Vector3d MinJerkPose::LinearVelocityAt(double t) const {
  if (duration_ <= 0.0) return Eigen::Vector3d::Zero();
  const double rate = MinJerkRate(t / duration_) / duration_;
  return rate * (X_W_end_.translation() - X_W_start_.translation());
}

double MinJerkScalar(double a, double b, double duration, double t) {
  if (duration <= 0.0) return b;
  return a + (b - a) * MinJerk(t / duration);
}

}  // namespace nicobench::sim
