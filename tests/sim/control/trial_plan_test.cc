#include "sim/control/trial_plan.h"

#include <gtest/gtest.h>

#include <map>
#include <set>

namespace nicobench::sim {
namespace {

std::vector<ObjectSpec> Objects(int n) {
  std::vector<ObjectSpec> objects(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) objects[i].name = "object" + std::to_string(i);
  return objects;
}

const TableRegion kRegion{0.20, 0.32, -0.25, -0.05};

TEST(TrialPlanTest, FullRunIsBalanced) {
  const std::vector<ObjectSpec> objects = Objects(14);
  std::map<int, int> per_action;
  std::map<std::pair<int, int>, int> per_action_object;
  std::map<std::tuple<int, int, int>, int> per_action_object_grasp;
  for (std::int64_t t = 0; t < 4200; ++t) {
    TrialPlan plan;
    AssignTrial(99, t, objects, plan);
    const int a = static_cast<int>(plan.action);
    ++per_action[a];
    ++per_action_object[{a, plan.object}];
    ++per_action_object_grasp[{a, plan.object, static_cast<int>(plan.grasp)}];
  }
  for (int a = 0; a < kActionCount; ++a) {
    EXPECT_EQ(per_action[a], 600);
    for (int o = 0; o < 14; ++o) {
      // 600 = 14 * 42 + 12: every object 42 or 43 times per action.
      const int n = per_action_object[std::make_pair(a, o)];
      EXPECT_GE(n, 42) << a << " " << o;
      EXPECT_LE(n, 43) << a << " " << o;
      const auto action = static_cast<ActionKind>(a);
      if (action == ActionKind::kPick || action == ActionKind::kEat ||
          action == ActionKind::kPlace) {
        const int power = per_action_object_grasp[{a, o, 0}];
        const int precision = per_action_object_grasp[{a, o, 1}];
        EXPECT_LE(std::abs(power - precision), 1) << a << " " << o;
      } else {
        EXPECT_EQ(per_action_object_grasp[std::make_tuple(a, o, a - 1)], n);
      }
    }
  }
}

TEST(TrialPlanTest, ObjectsAllowingOneGraspAlwaysGetIt) {
  std::vector<ObjectSpec> objects = Objects(14);
  objects[2].allows_precision = false;
  objects[9].allows_power = false;
  for (std::int64_t t = 0; t < 700; ++t) {
    TrialPlan plan;
    AssignTrial(5, t, objects, plan);
    const bool grasping = plan.action <= ActionKind::kPlace;
    if (grasping && plan.object == 2) {
      EXPECT_EQ(plan.grasp, GraspKind::kPower);
    }
    if (grasping && plan.object == 9) {
      EXPECT_EQ(plan.grasp, GraspKind::kPrecision);
    }
  }
}

TEST(TrialPlanTest, DrawsDependOnlyOnSeedTrialAndAttempt) {
  const std::vector<ObjectSpec> objects = Objects(14);
  const TrialPlan a = PlanTrial(42, 17, 0, objects, kRegion);
  const TrialPlan b = PlanTrial(42, 17, 0, objects, kRegion);
  EXPECT_EQ(a.object_x, b.object_x);
  EXPECT_EQ(a.object_yaw, b.object_yaw);
  EXPECT_EQ(a.ode_seed, b.ode_seed);
  EXPECT_EQ(a.trial_seed, 42u);
  // Another trial, another seed, a retry: different draws, same assignment for the retry.
  EXPECT_NE(PlanTrial(42, 18, 0, objects, kRegion).object_x, a.object_x);
  EXPECT_NE(PlanTrial(43, 17, 0, objects, kRegion).object_x, a.object_x);
  const TrialPlan retry = PlanTrial(42, 17, 1, objects, kRegion);
  EXPECT_NE(retry.object_x, a.object_x);
  EXPECT_NE(retry.trial_seed, a.trial_seed);
  EXPECT_NE(retry.ode_seed, a.ode_seed);
  EXPECT_EQ(retry.action, a.action);
  EXPECT_EQ(retry.object, a.object);
  EXPECT_EQ(retry.grasp, a.grasp);
}

TEST(TrialPlanTest, VariationsStayInTheirRanges) {
  const std::vector<ObjectSpec> objects = Objects(14);
  std::set<double> xs;
  for (std::int64_t t = 0; t < 500; ++t) {
    const TrialPlan plan = PlanTrial(1, t, t % 3, objects, kRegion);
    EXPECT_GE(plan.object_x, kRegion.x_min);
    EXPECT_LT(plan.object_x, kRegion.x_max);
    EXPECT_GE(plan.object_y, kRegion.y_min);
    EXPECT_LT(plan.object_y, kRegion.y_max);
    EXPECT_GE(plan.object_yaw, -M_PI);
    EXPECT_LT(plan.object_yaw, M_PI);
    EXPECT_GE(plan.tempo, 0.9);
    EXPECT_LT(plan.tempo, 1.1);
    for (double f : plan.phase_factor) {
      EXPECT_GE(f, 0.9);
      EXPECT_LT(f, 1.1);
    }
    for (const Eigen::Vector3d& j : plan.waypoint_jitter) EXPECT_LE(j.cwiseAbs().maxCoeff(), 0.01);
    xs.insert(plan.object_x);
  }
  EXPECT_EQ(xs.size(), 500u);
}

}  // namespace
}  // namespace nicobench::sim
