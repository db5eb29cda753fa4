// The learned IK network: a multilayer perceptron that maps a palm pose to the 6 arm
// joint angles in one forward pass, as the paper's platform does with its learned IK
// (an ONNX network). Ours is trained in C++ on forward-kinematics samples of our URDF
// (sim/control/ik_network_training.h) and runs on Eigen, no Python.
//
// Input (9 values): the palm TCP position p_WT (3, m) and the 6-D rotation
// representation of its orientation, the palm z axis (the palm normal) and x axis
// (along the fingers), 3 each. Zhou et al. (CVPR 2019, "On the continuity of rotation
// representations") show that 6-D is the smallest continuous encoding of SO(3);
// quaternions and Euler angles have jumps a network must learn around. A full pose fixes
// all 6 joints up to a few discrete branches, so no extra elbow input is needed; the
// branch is fixed by the training set (see the training header).
//
// Output: the joint angles, each an affine map of a network output: q = mean + scale * y.
// Hidden layers use tanh; the last layer is linear.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "sim/control/ik_solver.h"
#include "sim/model/robot_model.h"

namespace nicobench::sim {

inline constexpr int kIkNetworkInputs = 9;
// Widest layer the allocation-free forward pass supports.
inline constexpr int kIkNetworkMaxWidth = 512;

using IkNetworkInput = Eigen::Matrix<double, kIkNetworkInputs, 1>;

struct IkNetworkLayer {
  Eigen::MatrixXf weights;  // [outputs x inputs]
  Eigen::VectorXf bias;     // [outputs]
};

struct IkNetwork {
  // Hidden layers (tanh) then the linear output layer (kNumArmJoints outputs).
  std::vector<IkNetworkLayer> layers;
  // Input normalisation: x_n = (x - input_mean) / input_scale, per component.
  IkNetworkInput input_mean = IkNetworkInput::Zero();
  IkNetworkInput input_scale = IkNetworkInput::Ones();
  // Output de-normalisation: q = output_mean + output_scale * y, per joint.
  ArmVector output_mean = ArmVector::Zero();
  ArmVector output_scale = ArmVector::Ones();
};

// The 9 inputs of a palm pose: position, z axis, x axis.
IkNetworkInput EncodeIkInput(const Eigen::Isometry3d& X_WT);

// True when the layer sizes chain (9 -> ... -> 6), every width is <= kIkNetworkMaxWidth,
// and every value is finite; `why` receives the first problem.
bool IsValidIkNetwork(const IkNetwork& network, std::string* why);

// One forward pass (no clamping to the joint limits). Allocation-free.
// @pre IsValidIkNetwork(network).
ArmVector EvaluateIkNetwork(const IkNetwork& network, const Eigen::Isometry3d& X_WT);

struct NetworkIkOptions {
  // When the network's answer misses the tolerances of the IkOptions passed to Solve,
  // refine it with SolveIk warm-started from it. Off = the raw network (its result is
  // then simply reported as not converged).
  bool refine = true;
};

// The network behind the IkSolver interface, for the palm TCP.
//  - IkOptions::free_rotation_about_z: the spin about the palm normal is free, but the
//    network needs a full pose; it takes the spin of q_start's palm, turned by the
//    smallest rotation onto the target normal (what a warm-started DLS solve also
//    converges towards), so successive path frames stay on one smooth branch.
//  - orientation_weight == 0 (position only): the orientation of q_start's palm.
//  - other TCPs (finger tips): the network was trained for the palm, so SolveIk.
// Errors and `converged` are measured exactly as SolveIk measures them.
class NetworkIkSolver final : public IkSolver {
 public:
  // `model` must outlive the solver. @throws InputError when the network is invalid.
  NetworkIkSolver(const RobotModel& model, IkNetwork network, NetworkIkOptions options = {});
  IkResult Solve(const Eigen::Isometry3d& X_WT_target, const ArmVector& q_start,
                 const IkOptions& options) const override;
  IkMethod method() const override { return IkMethod::kNetwork; }
  const IkNetwork& network() const { return network_; }

 private:
  // The palm pose errors of q against the target, as SolveIk measures them.
  IkResult Evaluate(const Eigen::Isometry3d& X_WT_target, const ArmVector& q,
                    const IkOptions& options) const;

  const RobotModel& model_;
  IkNetwork network_;
  NetworkIkOptions options_;
};

}  // namespace nicobench::sim
