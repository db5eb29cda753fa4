// Physics steps per second of the full World: arm, 13-joint hand and one object on the
// table, at the default step (1/120 s, 2 steps per 60 Hz frame). Target: >= 10,000 steps/s
// on one core (the generator needs ~11,000 at this step size).
#include <benchmark/benchmark.h>

#include <cmath>

#include "sim/control/hand_synergy.h"
#include "sim/world/world.h"

namespace {

using nicobench::sim::ArmVector;
using nicobench::sim::World;

// Arm moving through a reach while the hand closes and opens: contacts between the hand
// and the object appear and disappear as in a real trial.
void BM_WorldStep(benchmark::State& state) {
  namespace sim = nicobench::sim;
  const sim::RobotModel& model = sim::DefaultRobotModel();
  World world(model);
  const sim::ObjectSpec& object = sim::AllObjects()[state.range(0)];
  const sim::Synergy open = sim::SynergyFor(sim::HandConfiguration::kOpen);
  const sim::Synergy power = sim::SynergyFor(sim::HandConfiguration::kPower);
  auto reset = [&] {
    World::SeedOdeRandom(1);
    world.Reset(sim::HomeConfiguration(), sim::FingerTargets(open));
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.translation() =
        Eigen::Vector3d(0.30, -0.15, sim::Table().top_height_m + object.rest_height_m);
    world.PlaceObject(object, X);
  };
  reset();
  ArmVector reach = sim::HomeConfiguration();
  reach[1] += 0.4;
  reach[3] += 0.4;
  std::int64_t steps = 0;
  for (auto _ : state) {
    const double t = world.time();
    const double s = 0.5 - 0.5 * std::cos(t * M_PI);
    world.SetArmTargets(sim::HomeConfiguration() + s * (reach - sim::HomeConfiguration()));
    world.SetFingerTargets(sim::FingerTargets(sim::Interpolate(open, power, s)));
    world.Step();
    ++steps;
    if (world.faulted() || world.time() > 10.0) {
      state.PauseTiming();
      reset();
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(steps);
  state.SetLabel(object.name + ", dt 1/120 s");
}
BENCHMARK(BM_WorldStep)->Arg(1)->Arg(7)->Arg(12)->Unit(benchmark::kMicrosecond);

// The robot alone holding a pose (no contacts): the floor of the per-step cost.
void BM_WorldStepNoObject(benchmark::State& state) {
  namespace sim = nicobench::sim;
  World world(sim::DefaultRobotModel());
  world.Reset(sim::HomeConfiguration(),
              sim::FingerTargets(sim::SynergyFor(sim::HandConfiguration::kOpen)));
  for (auto _ : state) world.Step();
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_WorldStepNoObject)->Unit(benchmark::kMicrosecond);

}  // namespace
