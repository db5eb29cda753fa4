// Training the learned IK network (sim/control/network_ik.h) on forward-kinematics
// samples of our URDF, and its held-out error report.
//
// Training set: arm configurations drawn uniformly inside the joint limits (URDF), kept
// when the palm lies in the actions' workspace (WorkspaceBox below); the target of each
// sample is the configuration, the input its palm pose. Uniform joint sampling is what
// the learned-IK literature does for a manipulator's workspace, and a pose whose joints
// came from one configuration is always reachable.
// Optimiser: Adam (Kingma and Ba 2015) on the mean squared error of the normalised joint
// angles, minibatches, learning rate decayed geometrically from learning_rate to
// final_learning_rate. Gradients are summed over fixed chunks of each minibatch in chunk
// order, so the weights are bit-identical for any thread count.
// Every random draw comes from nicobench::Rng keyed by the seed and a fixed stream.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/common/parallelism.h"
#include "sim/control/network_ik.h"
#include "sim/model/robot_model.h"

namespace nicobench::sim {

// The palm positions the actions command, with margins (m, world frame).
struct WorkspaceBox {
  Eigen::Vector3d lower = Eigen::Vector3d::Zero();
  Eigen::Vector3d upper = Eigen::Vector3d::Zero();
  bool Contains(const Eigen::Vector3d& p) const {
    return (p.array() >= lower.array()).all() && (p.array() <= upper.array()).all();
  }
};
// ObjectRegion() widened by 0.10 m (pregrasp offsets, tilted palms, push and place
// targets beside the object), from the table top to 0.10 m above the mouth position
// (Eat), x from 0.05 m (the home pose's palm is near the body) .
WorkspaceBox ActionWorkspace();

// The joint range the actions use, intersected with the URDF limits when sampling:
// the 1st..99th percentile range of the arm angles logged by 140 DLS trials (seed 3)
// widened by 15 deg, (-33..37, -30..53, -60..47, -100..0, -67..80, 0..50) deg measured.
// Outside it the same palm pose has other joint solutions (for example r_arm_x and
// r_wrist_z rolled against each other) that a regression network would average. The
// elbow and wrist ranges are the URDF limits (the actions use all of them).
// `lower` selects the lower or the upper bound (rad).
ArmVector ActionJointRange(bool lower);

struct IkTrainingOptions {
  std::uint64_t seed = 0;
  int training_samples = 50000;
  int held_out_samples = 2000;
  std::vector<int> hidden = {128, 128, 128};
  int epochs = 30;
  int batch_size = 256;
  double learning_rate = 3e-3;
  double final_learning_rate = 5e-5;
  // Adam's moment decay rates and epsilon (the paper's defaults).
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

// "key=value" lines of every option: what a cached model is matched on.
std::string DescribeIkTrainingOptions(const IkTrainingOptions& options);
// @throws InputError naming the option when a value is out of range.
void ValidateIkTrainingOptions(const IkTrainingOptions& options);

struct ErrorPercentiles {
  double p50 = 0, p90 = 0, p99 = 0, max = 0;
};
// Percentiles (nearest rank) of `values` (copied and sorted). @pre !values.empty().
ErrorPercentiles ComputePercentiles(std::vector<double> values);

// Full-pose errors on the held-out poses (FK of held-out configurations; not used in
// training): position (m) and orientation (rad, angle of R_target R^T).
struct IkTrainingReport {
  int held_out_poses = 0;
  ErrorPercentiles network_position_m, network_orientation_rad;  // the raw network
  // SolveIk (default IkOptions) warm-started from the network's answer.
  ErrorPercentiles refined_position_m, refined_orientation_rad;
  // SolveIk (default IkOptions) from the home configuration, the reference.
  ErrorPercentiles dls_position_m, dls_orientation_rad;
  double refined_converged_fraction = 0;
  double dls_converged_fraction = 0;
  double final_training_loss = 0;  // mean squared normalised joint error, last epoch
  double training_seconds = 0;     // wall clock of sampling + training (not the report)
  int threads = 0;
};

struct TrainedIkNetwork {
  IkNetwork network;
  IkTrainingOptions options;
  IkTrainingReport report;
  std::string kinematics_hash;  // IkKinematicsHash of the model it was trained on
  std::string source_tree;      // GeneratorSourceTree of the code that trained it ("": unknown)
};

// A hash (FNV-1a, 16 hex digits) of everything the palm's forward kinematics depends on:
// the arm joints' origins, axes and limits along the chain and the palm TCP frame, so a
// cached network is retrained whenever the URDF's kinematics change.
std::string IkKinematicsHash(const RobotModel& model);

// FNV-1a (16 hex digits) of the network's weights and normalisation: names the network a
// dataset was generated with, whatever file it came from.
std::string IkNetworkHash(const IkNetwork& network);

// Samples, trains and evaluates. Deterministic from options.seed; identical weights for
// any `parallelism`. @throws InputError on invalid options.
TrainedIkNetwork TrainIkNetwork(const RobotModel& model, const IkTrainingOptions& options,
                                const Parallelism& parallelism);

// The held-out report of an existing network (used by TrainIkNetwork).
IkTrainingReport EvaluateIkNetworkOnHeldOut(const RobotModel& model, const IkNetwork& network,
                                            const IkTrainingOptions& options);

}  // namespace nicobench::sim
