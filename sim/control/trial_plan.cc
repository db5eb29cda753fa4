#include "sim/control/trial_plan.h"

#include <numbers>

#include "core/common/check.h"

namespace nicobench::sim {
namespace {
// The whole-run stream of the plan's rotations; above core's Stream values (which start at
// 2^40 and count up by one), so it never collides with them.
constexpr std::uint64_t kTrialPlanStream = (1ull << 40) + 0x7000;
}  // namespace

void AssignTrial(std::uint64_t run_seed, std::int64_t trial, const std::vector<ObjectSpec>& objects,
                 TrialPlan& plan) {
  const int object_count = static_cast<int>(objects.size());
  NB_DEMAND(trial >= 0 && object_count > 0);
  // Per-action rotations of the object and grasp cycles, drawn once per run.
  Rng rotations(run_seed, kTrialPlanStream);
  std::array<std::uint64_t, kActionCount> object_offset{};
  std::array<std::uint64_t, kActionCount> grasp_offset{};
  for (int a = 0; a < kActionCount; ++a) {
    object_offset[a] = rotations.UniformInt(static_cast<std::uint64_t>(object_count));
    grasp_offset[a] = rotations.UniformInt(2);
  }
  const int a = static_cast<int>(trial % kActionCount);
  const std::int64_t k = trial / kActionCount;
  plan.trial = trial;
  plan.action = static_cast<ActionKind>(a);
  plan.object = static_cast<int>((k + static_cast<std::int64_t>(object_offset[a])) % object_count);
  switch (plan.action) {
    case ActionKind::kPick:
    case ActionKind::kEat:
    case ActionKind::kPlace:
      plan.grasp = ((k / object_count + static_cast<std::int64_t>(grasp_offset[a])) % 2 == 0)
                       ? GraspKind::kPower
                       : GraspKind::kPrecision;
      {
        const ObjectSpec& object = objects[static_cast<std::size_t>(plan.object)];
        if (plan.grasp == GraspKind::kPower && !object.allows_power)
          plan.grasp = GraspKind::kPrecision;
        if (plan.grasp == GraspKind::kPrecision && !object.allows_precision)
          plan.grasp = GraspKind::kPower;
      }
      break;
    case ActionKind::kPush:
      plan.grasp = GraspKind::kPush;
      break;
    case ActionKind::kTap:
      plan.grasp = GraspKind::kTap;
      break;
    case ActionKind::kPoint:
      plan.grasp = GraspKind::kPoint;
      break;
    case ActionKind::kWave:
      plan.grasp = GraspKind::kWave;
      break;
  }
}

TrialPlan PlanTrial(std::uint64_t run_seed, std::int64_t trial, int attempt,
                    const std::vector<ObjectSpec>& objects, const TableRegion& region) {
  NB_DEMAND(attempt >= 0);
  NB_DEMAND(region.x_min < region.x_max && region.y_min < region.y_max);
  TrialPlan plan;
  AssignTrial(run_seed, trial, objects, plan);
  plan.attempt = attempt;
  const auto stream = static_cast<std::uint64_t>(trial);
  plan.trial_seed = attempt == 0
                        ? run_seed
                        : Rng(run_seed, stream).DeriveSeed(static_cast<std::uint64_t>(attempt));

  // The draws, in a fixed order: never reorder (datasets depend on it).
  Rng rng(plan.trial_seed, stream);
  plan.ode_seed = rng.DeriveSeed(0x0de);
  plan.object_x = rng.Uniform(region.x_min, region.x_max);
  plan.object_y = rng.Uniform(region.y_min, region.y_max);
  plan.object_yaw = rng.Uniform(-std::numbers::pi, std::numbers::pi);
  plan.tempo = rng.Uniform(0.9, 1.1);
  for (double& factor : plan.phase_factor) factor = rng.Uniform(0.9, 1.1);
  for (Eigen::Vector3d& jitter : plan.waypoint_jitter) {
    for (int i = 0; i < 3; ++i) jitter[i] = rng.Uniform(-0.01, 0.01);
  }
  plan.extra = rng.Uniform();
  return plan;
}

}  // namespace nicobench::sim
