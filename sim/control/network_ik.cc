#include "sim/control/network_ik.h"

#include <cmath>
#include <sstream>
#include <string>

#include "core/common/check.h"
#include "sim/model/kinematics.h"

namespace nicobench::sim {
namespace {

// Activations live in fixed-capacity vectors on the stack: no heap allocation per solve.
using Activation = Eigen::Matrix<float, Eigen::Dynamic, 1, 0, kIkNetworkMaxWidth, 1>;

ArmVector Clamp(const RobotModel& model, const ArmVector& q) {
  return q.cwiseMax(model.arm_lower()).cwiseMin(model.arm_upper());
}

// The rotation that turns the unit vector a onto b by the smallest angle.
Eigen::Matrix3d Align(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

// Angle between the z axes of two rotations (the free-spin orientation error of SolveIk).
double NormalAngle(const Eigen::Matrix3d& R_target, const Eigen::Matrix3d& R) {
  const Eigen::Vector3d z = R.col(2), z_target = R_target.col(2);
  return std::atan2(z.cross(z_target).norm(), z.dot(z_target));
}

}  // namespace

IkNetworkInput EncodeIkInput(const Eigen::Isometry3d& X_WT) {
  IkNetworkInput x;
  x << X_WT.translation(), X_WT.linear().col(2), X_WT.linear().col(0);
  return x;
}

bool IsValidIkNetwork(const IkNetwork& network, std::string* why) {
  std::ostringstream problem;
  if (network.layers.size() < 1) {
    problem << "no layers";
  } else {
    Eigen::Index inputs = kIkNetworkInputs;
    for (std::size_t i = 0; i < network.layers.size(); ++i) {
      const IkNetworkLayer& layer = network.layers[i];
      const bool last = i + 1 == network.layers.size();
      if (layer.weights.cols() != inputs || layer.bias.size() != layer.weights.rows() ||
          layer.weights.rows() < 1 || layer.weights.rows() > kIkNetworkMaxWidth ||
          (last && layer.weights.rows() != kNumArmJoints)) {
        problem << "layer " << i << ": weights " << layer.weights.rows() << "x"
                << layer.weights.cols() << " and bias " << layer.bias.size()
                << " do not chain (expected " << inputs << " inputs"
                << (last ? ", 6 outputs" : "") << ")";
        break;
      }
      if (!layer.weights.allFinite() || !layer.bias.allFinite()) {
        problem << "layer " << i << ": non-finite weights";
        break;
      }
      inputs = layer.weights.rows();
    }
    if (problem.tellp() == 0 &&
        (!network.input_mean.allFinite() || !network.input_scale.allFinite() ||
         (network.input_scale.array() <= 0).any() || !network.output_mean.allFinite() ||
         !network.output_scale.allFinite())) {
      problem << "non-finite or non-positive normalisation";
    }
  }
  if (why != nullptr) *why = problem.str();
  return problem.tellp() == 0;
}

ArmVector EvaluateIkNetwork(const IkNetwork& network, const Eigen::Isometry3d& X_WT) {
  Activation a =
      ((EncodeIkInput(X_WT) - network.input_mean).cwiseQuotient(network.input_scale)).cast<float>();
  Activation z;
  const std::size_t n = network.layers.size();
  for (std::size_t i = 0; i < n; ++i) {
    const IkNetworkLayer& layer = network.layers[i];
    z.noalias() = layer.weights * a;
    z += layer.bias;
    if (i + 1 < n) {
      a = z.array().tanh().matrix();
    } else {
      a = z;
    }
  }
  return network.output_mean + network.output_scale.cwiseProduct(a.head<kNumArmJoints>().cast<double>());
}

NetworkIkSolver::NetworkIkSolver(const RobotModel& model, IkNetwork network,
                                 NetworkIkOptions options)
    : model_(model), network_(std::move(network)), options_(options) {
  std::string why;
  NB_THROW_UNLESS(IsValidIkNetwork(network_, &why), "IK network: " << why);
}

IkResult NetworkIkSolver::Solve(const Eigen::Isometry3d& X_WT_target, const ArmVector& q_start,
                                const IkOptions& options) const {
  if (options.tcp != Tcp::kPalm) return SolveIk(model_, X_WT_target, q_start, options);
  const bool position_only = options.orientation_weight == 0.0;
  Eigen::Isometry3d X_query = X_WT_target;
  if (options.free_rotation_about_z || position_only) {
    const Eigen::Matrix3d R_start =
        TcpPose(model_, Clamp(model_, q_start), options.q_finger, Tcp::kPalm).linear();
    X_query.linear() = position_only
                           ? R_start
                           : Eigen::Matrix3d(Align(R_start.col(2), X_WT_target.linear().col(2)) *
                                             R_start);
  }
  const IkResult network = Evaluate(X_WT_target, Clamp(model_, EvaluateIkNetwork(network_, X_query)),
                                     options);
  if (network.converged || !options_.refine) return network;
  // Refinement starts from the better of the network's answer and q_start. Along a path
  // q_start is the last frame's solution, a few millimetres away, while the network errs
  // by about 2 cm: starting there keeps consecutive frames on one branch and converges in
  // the path's few iterations. SolveIk's first attempt only accepts improving steps, so
  // the refined pose is never worse than its start.
  const IkResult warm = Evaluate(X_WT_target, Clamp(model_, q_start), options);
  const double weight = options.orientation_weight;
  const bool warm_better = warm.position_error_m + weight * warm.orientation_error_rad <
                           network.position_error_m + weight * network.orientation_error_rad;
  return SolveIk(model_, X_WT_target, warm_better ? warm.q : network.q, options);
}

IkResult NetworkIkSolver::Evaluate(const Eigen::Isometry3d& X_WT_target, const ArmVector& q,
                                   const IkOptions& options) const {
  const bool position_only = options.orientation_weight == 0.0;
  IkResult result;
  result.q = q;
  const Eigen::Isometry3d X = TcpPose(model_, q, options.q_finger, Tcp::kPalm);
  result.position_error_m = (X_WT_target.translation() - X.translation()).norm();
  result.orientation_error_rad =
      options.free_rotation_about_z ? NormalAngle(X_WT_target.linear(), X.linear())
                                    : RotationError(X_WT_target.linear(), X.linear()).norm();
  result.converged = result.position_error_m < options.position_tolerance_m &&
                     (position_only || result.orientation_error_rad < options.orientation_tolerance_rad);
  return result;
}

}  // namespace nicobench::sim
