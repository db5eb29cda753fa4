#include "sim/control/ik.h"

#include <Eigen/Cholesky>
#include <array>
#include <cmath>
#include <limits>

#include "core/common/random.h"
#include "sim/model/kinematics.h"

namespace nicobench::sim {
namespace {

// Fixed key of the restart configurations: the solver is a pure function of its inputs.
constexpr std::uint64_t kRestartSeed = 0x1c0ffee;

struct Residual {
  Eigen::Matrix<double, 6, 1> e;  // [position error; weight * rotation error]
  double position_error = 0;
  double orientation_error = 0;
  double cost = 0;  // 0.5 |e|^2
};

Residual Evaluate(const Eigen::Isometry3d& X_target, const Eigen::Isometry3d& X, double w,
                  bool free_z) {
  Residual r;
  r.e.head<3>() = X_target.translation() - X.translation();
  Eigen::Vector3d rot;
  if (free_z) {
    // The rotation vector that turns the current z axis onto the target's.
    const Eigen::Vector3d z = X.linear().col(2), z_target = X_target.linear().col(2);
    const Eigen::Vector3d c = z.cross(z_target);
    const double s = c.norm();
    const double angle = std::atan2(s, z.dot(z_target));
    rot = s > 1e-12 ? Eigen::Vector3d(c * (angle / s)) : Eigen::Vector3d::Zero();
    if (s <= 1e-12 && angle > 1.0) rot = X.linear().col(0) * angle;  // opposite axes
  } else {
    rot = RotationError(X_target.linear(), X.linear());
  }
  r.e.tail<3>() = w * rot;
  r.position_error = r.e.head<3>().norm();
  r.orientation_error = rot.norm();
  r.cost = 0.5 * r.e.squaredNorm();
  return r;
}

bool Converged(const Residual& r, const IkOptions& o) {
  return r.position_error < o.position_tolerance_m &&
         (o.orientation_weight == 0.0 || r.orientation_error < o.orientation_tolerance_rad);
}

ArmVector Clamp(const RobotModel& model, const ArmVector& q) {
  return q.cwiseMax(model.arm_lower()).cwiseMin(model.arm_upper());
}

}  // namespace

IkResult SolveIk(const RobotModel& model, const Eigen::Isometry3d& X_WT_target,
                 const ArmVector& q_start, const IkOptions& options) {
  const double w = options.orientation_weight;
  IkResult best;
  best.q = Clamp(model, q_start);
  double best_cost = std::numeric_limits<double>::infinity();
  int total_iterations = 0;

  for (int attempt = 0; attempt <= options.restarts; ++attempt) {
    ArmVector q = Clamp(model, q_start);
    if (attempt > 0) {
      // Spread restarts: from the warm start towards a fixed random configuration.
      Rng rng(kRestartSeed, static_cast<std::uint64_t>(attempt));
      ArmVector q_random;
      for (int i = 0; i < kNumArmJoints; ++i) {
        q_random[i] = rng.Uniform(model.arm_lower()[i], model.arm_upper()[i]);
      }
      const double blend = std::min(1.0, 0.35 * attempt);
      q = Clamp(model, q + blend * (q_random - q));
    }
    Eigen::Isometry3d X;
    TcpJacobian J = ComputeTcpJacobian(model, q, options.q_finger, options.tcp, &X);
    Residual r = Evaluate(X_WT_target, X, w, options.free_rotation_about_z);
    double lambda = options.damping;
    for (int it = 0; it < options.max_iterations; ++it) {
      if (Converged(r, options)) break;
      ++total_iterations;
      TcpJacobian Jw = J;
      if (options.free_rotation_about_z) {
        // Rotation about the current z axis changes nothing: project it out.
        const Eigen::Vector3d z = X.linear().col(2);
        Jw.bottomRows<3>() = (Eigen::Matrix3d::Identity() - z * z.transpose()) * J.bottomRows<3>();
      }
      Jw.bottomRows<3>() *= w;
      // Levenberg-Marquardt step with joint-limit projection: joints pinned at a limit
      // and pushed outwards are frozen so the others can take up the error.
      const ArmVector g = Jw.transpose() * r.e;
      Eigen::Matrix<double, 6, 6> H = Jw.transpose() * Jw;
      std::array<bool, kNumArmJoints> frozen{};
      for (int i = 0; i < kNumArmJoints; ++i) {
        const bool at_lower = q[i] <= model.arm_lower()[i] + 1e-12 && g[i] < 0;
        const bool at_upper = q[i] >= model.arm_upper()[i] - 1e-12 && g[i] > 0;
        frozen[i] = at_lower || at_upper;
        if (frozen[i]) {
          H.row(i).setZero();
          H.col(i).setZero();
          H(i, i) = 1.0;
        }
      }
      bool improved = false;
      for (int tries = 0; tries < 12 && !improved; ++tries) {
        Eigen::Matrix<double, 6, 6> A = H;
        A.diagonal().array() += lambda * (1.0 + H.diagonal().array());
        ArmVector dq = A.ldlt().solve(g);
        for (int i = 0; i < kNumArmJoints; ++i) {
          if (frozen[i]) dq[i] = 0;
        }
        // Limit the step so the linearisation stays meaningful.
        const double max_step = 0.5;
        if (dq.cwiseAbs().maxCoeff() > max_step) dq *= max_step / dq.cwiseAbs().maxCoeff();
        const ArmVector q_new = Clamp(model, q + dq);
        Eigen::Isometry3d X_new;
        const TcpJacobian J_new =
            ComputeTcpJacobian(model, q_new, options.q_finger, options.tcp, &X_new);
        const Residual r_new = Evaluate(X_WT_target, X_new, w, options.free_rotation_about_z);
        if (r_new.cost < r.cost) {
          q = q_new;
          J = J_new;
          X = X_new;
          r = r_new;
          lambda = std::max(lambda * 0.3, 1e-9);
          improved = true;
        } else {
          lambda *= 10.0;
        }
      }
      if (!improved) break;  // stuck in a local minimum (or at the limits)
    }
    if (r.cost < best_cost) {
      best_cost = r.cost;
      best.q = q;
      best.position_error_m = r.position_error;
      best.orientation_error_rad = r.orientation_error;
      best.converged = Converged(r, options);
    }
    if (best.converged) break;
  }
  best.iterations = total_iterations;
  return best;
}

}  // namespace nicobench::sim
