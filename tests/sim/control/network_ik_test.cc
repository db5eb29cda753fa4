#include "sim/control/network_ik.h"

#include <gtest/gtest.h>

#include <Eigen/SVD>
#include <cmath>

#include "core/common/check.h"
#include "core/common/random.h"
#include "sim/control/ik_network_cache.h"
#include "sim/control/ik_network_training.h"
#include "sim/model/kinematics.h"
#include "sim/world/world.h"

namespace nicobench::sim {
namespace {

// A small configuration: trains in well under a second, and still learns the map.
IkTrainingOptions SmallOptions() {
  IkTrainingOptions o;
  o.seed = 11;
  o.training_samples = 6000;
  o.held_out_samples = 300;
  o.hidden = {32, 32};
  o.epochs = 12;
  o.batch_size = 128;
  return o;
}

const TrainedIkNetwork& SmallNetwork() {
  static const TrainedIkNetwork trained =
      TrainIkNetwork(DefaultRobotModel(), SmallOptions(), Parallelism(2));
  return trained;
}

// Poses the training never saw: FK of configurations in the actions' joint range, palm in
// the action workspace, from a stream of their own.
std::vector<std::pair<ArmVector, Eigen::Isometry3d>> FreshPoses(int count) {
  const RobotModel& model = DefaultRobotModel();
  const ArmVector lower = model.arm_lower().cwiseMax(ActionJointRange(true));
  const ArmVector upper = model.arm_upper().cwiseMin(ActionJointRange(false));
  std::vector<std::pair<ArmVector, Eigen::Isometry3d>> poses;
  Rng rng(777, 5);
  while (static_cast<int>(poses.size()) < count) {
    ArmVector q;
    for (int i = 0; i < kNumArmJoints; ++i) q[i] = rng.Uniform(lower[i], upper[i]);
    const Eigen::Isometry3d X = TcpPose(model, q, FingerVector::Zero(), Tcp::kPalm);
    if (ActionWorkspace().Contains(X.translation())) poses.emplace_back(q, X);
  }
  return poses;
}

TEST(NetworkIk, ForwardPassMatchesAHandComputedNetwork) {
  // One hidden unit: h = tanh(w . x_n + b), q_j = mean_j + scale_j * (v_j h + c_j).
  IkNetwork net;
  IkNetworkLayer hidden{Eigen::MatrixXf::Zero(1, kIkNetworkInputs), Eigen::VectorXf::Constant(1, 0.1f)};
  hidden.weights(0, 0) = 2.0f;  // position x
  hidden.weights(0, 5) = -1.0f;  // palm normal z
  IkNetworkLayer out{Eigen::MatrixXf::Zero(kNumArmJoints, 1), Eigen::VectorXf::Zero(kNumArmJoints)};
  for (int j = 0; j < kNumArmJoints; ++j) {
    out.weights(j, 0) = 0.5f * (j + 1);
    out.bias[j] = -0.1f * j;
  }
  net.layers = {hidden, out};
  net.input_mean[0] = 0.2;
  net.input_scale[0] = 0.5;
  net.output_mean = ArmVector::Constant(0.3);
  net.output_scale = ArmVector::Constant(2.0);
  ASSERT_TRUE(IsValidIkNetwork(net, nullptr));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.45, 0.0, 0.0);
  X.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const double h = std::tanh(2.0 * (0.45 - 0.2) / 0.5 - std::cos(0.4) + 0.1);
  const ArmVector q = EvaluateIkNetwork(net, X);
  for (int j = 0; j < kNumArmJoints; ++j) {
    EXPECT_NEAR(q[j], 0.3 + 2.0 * (0.5 * (j + 1) * h - 0.1 * j), 1e-5) << j;
  }
  // A layer that does not chain is rejected with a reason.
  net.layers[1].weights.resize(kNumArmJoints, 2);
  std::string why;
  EXPECT_FALSE(IsValidIkNetwork(net, &why));
  EXPECT_NE(why.find("layer 1"), std::string::npos) << why;
  EXPECT_THROW(NetworkIkSolver solver(DefaultRobotModel(), net), InputError);
}

TEST(NetworkIk, TrainingIsDeterministicForOneAndTwoThreads) {
  const RobotModel& model = DefaultRobotModel();
  IkTrainingOptions o = SmallOptions();
  o.training_samples = 1500;
  o.epochs = 3;
  o.held_out_samples = 20;
  const TrainedIkNetwork a = TrainIkNetwork(model, o, Parallelism(1));
  const TrainedIkNetwork b = TrainIkNetwork(model, o, Parallelism(2));
  ASSERT_EQ(a.network.layers.size(), b.network.layers.size());
  for (std::size_t l = 0; l < a.network.layers.size(); ++l) {
    EXPECT_TRUE(a.network.layers[l].weights == b.network.layers[l].weights) << l;
    EXPECT_TRUE(a.network.layers[l].bias == b.network.layers[l].bias) << l;
  }
  EXPECT_EQ(IkNetworkHash(a.network), IkNetworkHash(b.network));
  // Another seed gives another network.
  o.seed += 1;
  EXPECT_NE(IkNetworkHash(TrainIkNetwork(model, o, Parallelism(1)).network),
            IkNetworkHash(a.network));
}

// The report's percentiles describe the network on poses it never saw: the FK of its
// answer lands within the reported 90th percentile (with 25 % slack for the sample) for
// at least 80 % of fresh poses, and it is far better than the mid-range configuration.
TEST(NetworkIk, HeldOutErrorsMatchTheReportAndBeatAConstantGuess) {
  const RobotModel& model = DefaultRobotModel();
  const TrainedIkNetwork& trained = SmallNetwork();
  const IkTrainingReport& report = trained.report;
  EXPECT_EQ(report.held_out_poses, 300);
  EXPECT_LE(report.network_position_m.p50, report.network_position_m.p90);
  EXPECT_LE(report.network_position_m.p90, report.network_position_m.p99);
  EXPECT_LE(report.network_position_m.p99, report.network_position_m.max);
  const auto poses = FreshPoses(300);
  int within = 0;
  std::vector<double> network_error, constant_error;
  const ArmVector q_mid = trained.network.output_mean;
  for (const auto& [q_true, X] : poses) {
    const ArmVector q = EvaluateIkNetwork(trained.network, X);
    const double e = (TcpPose(model, q, FingerVector::Zero(), Tcp::kPalm).translation() -
                      X.translation()).norm();
    within += e <= 1.25 * report.network_position_m.p90;
    network_error.push_back(e);
    constant_error.push_back(
        (TcpPose(model, q_mid, FingerVector::Zero(), Tcp::kPalm).translation() - X.translation()).norm());
  }
  EXPECT_GE(within, 240);
  EXPECT_LT(ComputePercentiles(network_error).p50, 0.5 * ComputePercentiles(constant_error).p50);
  // Refinement reaches SolveIk's tolerances as often as DLS from home does.
  EXPECT_GE(report.refined_converged_fraction, report.dls_converged_fraction - 0.01);
  EXPECT_LE(report.refined_position_m.p90, IkOptions{}.position_tolerance_m);
}

// Behind the IkSolver interface: errors measured as SolveIk measures them, `converged`
// honest, refinement reaching what DLS reaches.
TEST(NetworkIk, SolverAgreesWithDlsAndForwardKinematics) {
  const RobotModel& model = DefaultRobotModel();
  const NetworkIkSolver raw(model, SmallNetwork().network, {.refine = false});
  const NetworkIkSolver refined(model, SmallNetwork().network, {.refine = true});
  const DlsIkSolver dls(model);
  EXPECT_EQ(raw.method(), IkMethod::kNetwork);
  EXPECT_EQ(dls.method(), IkMethod::kDls);
  IkOptions options;
  options.free_rotation_about_z = true;
  int dls_converged = 0, refined_converged = 0;
  for (const auto& [q_true, X] : FreshPoses(100)) {
    const ArmVector q_start = HomeConfiguration();
    const IkResult r = raw.Solve(X, q_start, options);
    const Eigen::Isometry3d X_r = TcpPose(model, r.q, FingerVector::Zero(), Tcp::kPalm);
    EXPECT_NEAR(r.position_error_m, (X_r.translation() - X.translation()).norm(), 1e-12);
    const double normal_angle = std::acos(std::clamp(X_r.linear().col(2).dot(X.linear().col(2)), -1.0, 1.0));
    EXPECT_NEAR(r.orientation_error_rad, normal_angle, 1e-6);
    EXPECT_EQ(r.iterations, 0);
    EXPECT_EQ(r.converged, r.position_error_m < options.position_tolerance_m &&
                               r.orientation_error_rad < options.orientation_tolerance_rad);
    EXPECT_TRUE((r.q.array() >= model.arm_lower().array()).all());
    EXPECT_TRUE((r.q.array() <= model.arm_upper().array()).all());
    const IkResult f = refined.Solve(X, q_start, options);
    EXPECT_LE(f.position_error_m, r.position_error_m + 1e-12);
    refined_converged += f.converged;
    dls_converged += dls.Solve(X, q_start, options).converged;
  }
  EXPECT_GE(refined_converged, dls_converged - 2);
  EXPECT_GE(refined_converged, 95);
}

// Along a path the warm start (the last frame's solution) lies millimetres from the next
// target while the network errs by centimetres: refinement starts there, so a path's
// few iterations converge and consecutive frames stay on one branch.
TEST(NetworkIk, RefinementStartsFromTheWarmStartWhenItIsCloser) {
  const RobotModel& model = DefaultRobotModel();
  const NetworkIkSolver refined(model, SmallNetwork().network, {.refine = true});
  IkOptions path;
  path.free_rotation_about_z = true;
  path.max_iterations = 12;
  path.restarts = 0;
  int converged = 0, poses = 0;
  for (const auto& [q_true, X] : FreshPoses(50)) {
    ArmVector q_near = q_true;
    q_near[0] += 0.01;  // about 0.01 rad from the answer: the previous frame's solution
    q_near = q_near.cwiseMin(model.arm_upper()).cwiseMax(model.arm_lower());
    const IkResult r = refined.Solve(X, q_near, path);
    ++poses;
    converged += r.converged;
    EXPECT_LT((r.q - q_true).norm(), 0.05) << "left the warm start's branch";
  }
  EXPECT_GE(converged, poses - 1);
}

// The fixed-spin mode (free_rotation_about_z off, as the pinch_spin approach solves): from
// a start on the target's position and normal but with another spin (0.15 rad along the
// arm's null space of the palm position and normal, which turns the palm about its
// normal), both the DLS reference and the refined network reach the target's whole
// orientation, its spin included (FK of the answer); the free mode keeps the start's spin.
// Starts that turn the spin by less than 0.05 rad are skipped.
TEST(NetworkIk, BothSolversHoldAGivenSpin) {
  const RobotModel& model = DefaultRobotModel();
  const NetworkIkSolver refined(model, SmallNetwork().network, {.refine = true});
  const DlsIkSolver dls(model);
  IkOptions held;
  held.free_rotation_about_z = false;
  IkOptions free = held;
  free.free_rotation_about_z = true;
  auto spin_error = [&](const ArmVector& q, const Eigen::Isometry3d& X) {
    const Eigen::Matrix3d R = TcpPose(model, q, FingerVector::Zero(), Tcp::kPalm).linear();
    return std::acos(std::clamp(R.col(0).dot(X.linear().col(0)), -1.0, 1.0));
  };
  int held_ok[2] = {0, 0}, free_kept_spin = 0, poses = 0;
  for (const auto& [q_true, X] : FreshPoses(200)) {
    Eigen::Isometry3d X_q;
    TcpJacobian J = ComputeTcpJacobian(model, q_true, FingerVector::Zero(), Tcp::kPalm, &X_q);
    const Eigen::Vector3d z = X_q.linear().col(2);
    TcpJacobian J_task = J;
    J_task.bottomRows<3>() = (Eigen::Matrix3d::Identity() - z * z.transpose()) * J.bottomRows<3>();
    const Eigen::JacobiSVD<TcpJacobian> svd(J_task, Eigen::ComputeFullV);
    const ArmVector v = svd.matrixV().col(5);
    // A step along v that turns the palm by about 0.15 rad about its normal.
    const double spin_rate = z.dot(J.bottomRows<3>() * v);
    if (std::abs(spin_rate) < 0.2) continue;
    const ArmVector q_start = q_true + (0.15 / spin_rate) * v;
    if ((q_start.array() < model.arm_lower().array()).any() ||
        (q_start.array() > model.arm_upper().array()).any() || spin_error(q_start, X) < 0.05)
      continue;
    ++poses;
    const IkSolver* solvers[2] = {&dls, &refined};
    for (int k = 0; k < 2; ++k) {
      const IkResult r = solvers[k]->Solve(X, q_start, held);
      if (!r.converged) continue;
      EXPECT_LT(spin_error(r.q, X), 2e-3 + held.orientation_tolerance_rad);
      held_ok[k] += 1;
    }
    // The free mode is already there: it keeps the start's spin.
    const IkResult f = dls.Solve(X, q_start, free);
    if (f.converged && spin_error(f.q, X) > 0.5 * spin_error(q_start, X)) ++free_kept_spin;
  }
  ASSERT_GE(poses, 20);
  EXPECT_GE(held_ok[0], poses - 3);
  EXPECT_GE(held_ok[1], held_ok[0] - 2);
  EXPECT_GE(free_kept_spin, poses - 3);
}

TEST(NetworkIk, MethodNames) {
  EXPECT_EQ(ParseIkMethod("network", "ik"), IkMethod::kNetwork);
  EXPECT_EQ(ParseIkMethod(IkMethodName(IkMethod::kDls), "ik"), IkMethod::kDls);
  try {
    ParseIkMethod("onnx", "generate.ik");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("generate.ik: expected network or dls"), std::string::npos);
  }
}

}  // namespace
}  // namespace nicobench::sim
