// IK solves per second: warm-started solves along a trajectory (what an action controller
// does every 60 Hz frame) and cold solves from a fixed start.
#include <benchmark/benchmark.h>

#include <vector>

#include "core/common/random.h"
#include "sim/control/ik.h"
#include "sim/model/kinematics.h"
#include "sim/world/world.h"

namespace {

namespace sim = nicobench::sim;

std::vector<Eigen::Isometry3d> Targets(const sim::RobotModel& model,
                                       std::vector<sim::ArmVector>* truth) {
  std::vector<Eigen::Isometry3d> targets;
  for (std::uint64_t i = 0; targets.size() < 256; ++i) {
    nicobench::Rng rng(99, i);
    sim::ArmVector q;
    for (int j = 0; j < sim::kNumArmJoints; ++j)
      q[j] = rng.Uniform(model.arm_lower()[j], model.arm_upper()[j]);
    const Eigen::Isometry3d X = sim::TcpPose(model, q, sim::FingerVector::Zero(), sim::Tcp::kPalm);
    if (X.translation().z() < sim::Table().top_height_m || X.translation().x() < 0.15) continue;
    targets.push_back(X);
    truth->push_back(q);
  }
  return targets;
}

// Warm start 0.05 rad away from the solution (one frame of motion).
void BM_IkWarmStart(benchmark::State& state) {
  const sim::RobotModel& model = sim::DefaultRobotModel();
  std::vector<sim::ArmVector> truth;
  const auto targets = Targets(model, &truth);
  std::size_t i = 0;
  int converged = 0;
  for (auto _ : state) {
    const sim::IkResult r =
        sim::SolveIk(model, targets[i], truth[i] + sim::ArmVector::Constant(0.05));
    converged += r.converged;
    benchmark::DoNotOptimize(r.q);
    i = (i + 1) % targets.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["converged"] = benchmark::Counter(converged, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_IkWarmStart)->Unit(benchmark::kMicrosecond);

void BM_IkColdStart(benchmark::State& state) {
  const sim::RobotModel& model = sim::DefaultRobotModel();
  std::vector<sim::ArmVector> truth;
  const auto targets = Targets(model, &truth);
  std::size_t i = 0;
  int converged = 0;
  for (auto _ : state) {
    const sim::IkResult r = sim::SolveIk(model, targets[i], sim::HomeConfiguration());
    converged += r.converged;
    benchmark::DoNotOptimize(r.q);
    i = (i + 1) % targets.size();
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["converged"] = benchmark::Counter(converged, benchmark::Counter::kAvgIterations);
}
BENCHMARK(BM_IkColdStart)->Unit(benchmark::kMicrosecond);

void BM_TcpJacobian(benchmark::State& state) {
  const sim::RobotModel& model = sim::DefaultRobotModel();
  const sim::ArmVector q = sim::HomeConfiguration();
  for (auto _ : state) {
    Eigen::Isometry3d X;
    benchmark::DoNotOptimize(
        sim::ComputeTcpJacobian(model, q, sim::FingerVector::Zero(), sim::Tcp::kPalm, &X));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_TcpJacobian);

}  // namespace
