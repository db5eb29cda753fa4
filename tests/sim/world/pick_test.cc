// Pick test for each of the 14 objects with every grasp type it allows: plan the grasp,
// approach, close the hand, lift; the object must rise at least 5 cm and stay there for
// 1 s of holding.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "sim/control/action_context.h"
#include "sim/control/hand_synergy.h"
#include "sim/control/ik.h"
#include "sim/model/kinematics.h"
#include "sim/world/grasp.h"
#include "sim/world/objects.h"
#include "sim/world/world.h"

namespace nicobench::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

struct PickOutcome {
  bool planned = false;
  bool attached = false;       // held by the grasp at the end of the hold
  double lift_m = 0;           // object rise at the end of the lift
  double min_hold_lift_m = 0;  // lowest rise during the 1 s hold
  std::string fault;
};

ArmVector Home() { return HomeConfiguration(); }

// Moves the arm targets from a to b (smoothstep) while blending the hand synergy.
void Move(World& world, const ArmVector& a, const ArmVector& b, const Synergy& s0,
          const Synergy& s1, double seconds) {
  const int n = static_cast<int>(std::lround(seconds / world.step_size()));
  for (int i = 1; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const double s = t * t * (3 - 2 * t);
    world.SetArmTargets(a + s * (b - a));
    world.SetFingerTargets(FingerTargets(Interpolate(s0, s1, s)));
    world.Step();
  }
}

// Moves the palm TCP along a straight line with slerped orientation, one IK solve per
// 60 Hz frame (warm-started from the previous solution), as an action controller does.
ArmVector MoveCartesian(World& world, const Eigen::Isometry3d& X_from,
                        const Eigen::Isometry3d& X_to, ArmVector q, const Synergy& s0,
                        const Synergy& s1, double seconds) {
  const int steps_per_frame = static_cast<int>(std::lround(1.0 / 60.0 / world.step_size()));
  const int frames = static_cast<int>(std::lround(seconds * 60.0));
  const Eigen::Quaterniond r0(X_from.linear()), r1(X_to.linear());
  IkOptions ik;
  ik.free_rotation_about_z = true;
  ArmVector q_prev = q;
  for (int f = 1; f <= frames; ++f) {
    const double t = static_cast<double>(f) / frames;
    const double s = t * t * (3 - 2 * t);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = r0.slerp(s, r1).toRotationMatrix();
    X.translation() = X_from.translation() + s * (X_to.translation() - X_from.translation());
    const IkResult r = SolveIk(world.model(), X, q_prev, ik);
    const ArmVector dq = (r.q - q_prev) * 60.0;
    q_prev = r.q;
    world.SetArmTargets(r.q, dq);
    world.SetFingerTargets(FingerTargets(Interpolate(s0, s1, s)));
    world.Step(steps_per_frame);
  }
  world.SetArmTargets(q_prev);
  return q_prev;
}

void Trace(const World& world, const char* phase, const Eigen::Vector3d& p0) {
  if (std::getenv("NB_PICK_TRACE") == nullptr) return;
  const HandContacts& c = world.HandObjectContacts();
  const Eigen::Vector3d d = world.ObjectPose().translation() - p0;
  std::printf(
      "  %-9s t=%.2f obj d=(%+.3f %+.3f %+.3f) contacts palm%d thumb%d idx%d mid%d pky%d "
      "attached %d table %d\n",
      phase, world.time(), d.x(), d.y(), d.z(), c.part[0], c.part[1], c.part[2], c.part[3],
      c.part[4], world.grasp_attached(), world.ObjectTouchesTable());
}

PickOutcome Pick(const ObjectSpec& object, GraspType type, const Eigen::Vector2d& xy) {
  PickOutcome out;
  const RobotModel& model = DefaultRobotModel();
  World world(model);
  World::SeedOdeRandom(7);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(xy.x(), xy.y(), Table().top_height_m + object.rest_height_m);
  const GraspPlan plan = PlanGrasp(model, object, X_WO, type, Home());
  out.planned = plan.feasible;
  if (!plan.feasible) return out;
  world.Reset(Home(), FingerTargets(plan.preshape));
  world.PlaceObject(object, X_WO);
  const double z0 = world.ObjectPose().translation().z();
  Move(world, Home(), Home(), plan.preshape, plan.preshape, 0.2);
  const Eigen::Vector3d p0 = X_WO.translation();
  if (std::getenv("NB_PICK_TRACE"))
    std::printf("%s tilt %.0f\n", object.name.c_str(), plan.tilt_deg);
  Move(world, Home(), plan.q_pregrasp, plan.preshape, plan.preshape, 1.0);
  Trace(world, "pregrasp", p0);
  ArmVector q = MoveCartesian(world, plan.X_WT_pregrasp, plan.X_WT_grasp, plan.q_pregrasp,
                              plan.preshape, plan.preshape, 0.8);
  Trace(world, "grasp", p0);
  Move(world, q, q, plan.preshape, plan.closed, 0.6);
  Trace(world, "closed", p0);
  Move(world, q, q, plan.closed, plan.closed, 0.2);
  Trace(world, "settled", p0);
  out.attached = world.grasp_attached();
  MoveCartesian(world, plan.X_WT_grasp, plan.X_WT_lift, q, plan.closed, plan.closed, 1.0);
  Trace(world, "lifted", p0);
  out.lift_m = world.ObjectPose().translation().z() - z0;
  out.min_hold_lift_m = out.lift_m;
  const int hold_steps = static_cast<int>(std::lround(1.0 / world.step_size()));
  for (int i = 0; i < hold_steps; ++i) {
    world.Step();
    out.min_hold_lift_m = std::min(out.min_hold_lift_m, world.ObjectPose().translation().z() - z0);
  }
  out.attached = world.grasp_attached();
  out.fault = world.fault().reason;
  return out;
}

class PickTest : public ::testing::TestWithParam<std::tuple<int, GraspType>> {};

TEST_P(PickTest, LiftsAtLeast5cmAndHoldsFor1s) {
  const ObjectSpec& object = AllObjects()[std::get<0>(GetParam())];
  const GraspType type = std::get<1>(GetParam());
  if (type == GraspType::kPower && !object.allows_power) GTEST_SKIP() << "no power grasp";
  if (type == GraspType::kPrecision && !object.allows_precision) {
    GTEST_SKIP() << "no precision grasp";
  }
  // Two places in the object region: its centre and a corner nearer the robot.
  const PlacementRegion& region = ObjectRegion();
  for (const Eigen::Vector2d& xy :
       {Eigen::Vector2d(0.5 * (region.x_min + region.x_max), 0.5 * (region.y_min + region.y_max)),
        Eigen::Vector2d(region.x_min + 0.02, region.y_min + 0.04)}) {
    SCOPED_TRACE(object.name + " at " + std::to_string(xy.x()) + ", " + std::to_string(xy.y()));
    const PickOutcome out = Pick(object, type, xy);
    ASSERT_TRUE(out.planned);
    EXPECT_EQ(out.fault, "");
    EXPECT_TRUE(out.attached);
    EXPECT_GE(out.lift_m, 0.05);
    EXPECT_GE(out.min_hold_lift_m, 0.05);
  }
}

INSTANTIATE_TEST_SUITE_P(AllObjects, PickTest,
                         ::testing::Combine(::testing::Range(0, kNumObjects),
                                            ::testing::Values(GraspType::kPower,
                                                              GraspType::kPrecision)),
                         [](const ::testing::TestParamInfo<PickTest::ParamType>& info) {
                           return AllObjects()[std::get<0>(info.param)].name +
                                  (std::get<1>(info.param) == GraspType::kPower ? "_power"
                                                                                : "_precision");
                         });

// The precision posture's pinch from the hand's kinematics: the pinch point is midway
// between the thumb and index tips, and the tips close to within two finger-pad radii
// (the thumb's target touches the index, so the pinch closes on an object of any
// thickness); the fingers outside the pinch stay behind the pinch point along the palm
// normal by more than a pad radius, so they do not meet the object before the pinch does.
TEST(PrecisionPinchTest, ThumbMeetsIndexAndTheOtherFingersStayBehind) {
  const RobotModel& model = DefaultRobotModel();
  const PrecisionPinch pinch = PrecisionPinchInPalm(model);
  EXPECT_LT((pinch.point_T - 0.5 * (pinch.thumb_tip_T + pinch.index_tip_T)).norm(), 1e-12);
  EXPECT_NEAR(pinch.axis_T.norm(), 1.0, 1e-12);
  EXPECT_EQ(GraspPointInPalm(AllObjects()[0], GraspType::kPrecision), pinch.point_T);
  const int index_distal = model.LinkIndex("r_index_distal");
  ASSERT_FALSE(model.links()[index_distal].collisions.empty());
  const double pad_radius = model.links()[index_distal].collisions.front().size.x();
  EXPECT_LE((pinch.thumb_tip_T - pinch.index_tip_T).norm(), 2.0 * pad_radius + 0.001);
  // In front of the palm (along its normal).
  EXPECT_GT(pinch.point_T.z(), 2.0 * pad_radius);

  // The pinch posture itself and the closed pinch_aim grasp (the other fingers following
  // the index, sim/control/pinch_posture.h).
  for (const Synergy& hand : {SynergyFor(HandConfiguration::kPrecision),
                              GraspClosed(GraspKind::kPrecision, PinchAimOptions{true})}) {
    const FingerVector q = FingerTargets(hand);
    const std::vector<Eigen::Isometry3d> X_WL = LinkPoses(model, ArmVector::Zero(), q);
    const Eigen::Isometry3d X_TW = TcpPose(model, X_WL, Tcp::kPalm).inverse();
    for (const char* finger : {"middle", "pinky"}) {
      for (const char* segment : {"proximal", "middle", "distal"}) {
        const int link = model.LinkIndex(std::string("r_") + finger + "_" + segment);
        for (const CollisionPrimitive& c : model.links()[link].collisions) {
          ASSERT_EQ(c.shape, ShapeType::kCapsule);
          const Eigen::Isometry3d X = X_TW * X_WL[link] * c.X_LG;
          for (double end : {-0.5, 0.5}) {
            const double z = (X * Eigen::Vector3d(0, 0, end * c.size.y())).z() + c.size.x();
            EXPECT_LT(z, pinch.point_T.z() - pad_radius)
                << finger << " " << segment << " at closure " << hand.finger_closure;
          }
        }
      }
    }
  }
}

}  // namespace
// The power pre-shape's thumb (power_aim) from the hand's kinematics: the open hand's
// thumb clearance is the smallest distance of a thumb capsule's surface from the palm's
// centre line; with PowerPreshape every object, centred at its power grasp site, clears
// the thumb on the approach: it is narrower than the clearance, or the thumb lies in the
// palm plane, behind the object's face.
TEST(PowerPreshapeTest, TheThumbClearsEveryObjectOnTheApproach) {
  const RobotModel& model = DefaultRobotModel();
  const char* kThumb[] = {"r_thumb_base", "r_thumb_proximal", "r_thumb_middle", "r_thumb_distal"};
  // The thumb capsules' lateral distance and depth (their surfaces) in the palm frame.
  auto thumb_extent = [&](const Synergy& hand, double* lateral, double* depth) {
    const std::vector<Eigen::Isometry3d> X_WL =
        LinkPoses(model, ArmVector::Zero(), FingerTargets(hand));
    const Eigen::Isometry3d X_TW = TcpPose(model, X_WL, Tcp::kPalm).inverse();
    *lateral = 1.0;
    *depth = -1.0;
    for (const char* name : kThumb) {
      const int link = model.LinkIndex(name);
      for (const CollisionPrimitive& c : model.links()[link].collisions) {
        const Eigen::Isometry3d X = X_TW * X_WL[link] * c.X_LG;
        for (double end : {-0.5, 0.5}) {
          const Eigen::Vector3d p = X * Eigen::Vector3d(0, 0, end * c.size.y());
          *lateral = std::min(*lateral, std::abs(p.y()) - c.size.x());
          *depth = std::max(*depth, p.z() + c.size.x());
        }
      }
    }
  };
  double lateral = 0.0, depth = 0.0;
  thumb_extent(SynergyFor(HandConfiguration::kOpen), &lateral, &depth);
  const double clearance = OpenHandThumbClearance(model);
  EXPECT_GT(clearance, 0.010);
  EXPECT_LT(clearance, 0.025);  // inside the palm's half width
  EXPECT_NEAR(lateral, clearance, 1e-6);

  int palm_plane = 0;
  for (const ObjectSpec& object : AllObjects()) {
    if (!object.allows_power) continue;
    const Synergy preshape = PowerPreshape(model, object);
    SCOPED_TRACE(object.name);
    // Only the thumb's rotation differs from the open hand.
    Synergy open = SynergyFor(HandConfiguration::kOpen);
    open.thumb_rotation = preshape.thumb_rotation;
    EXPECT_EQ(preshape, open);
    thumb_extent(preshape, &lateral, &depth);
    const double half_width = 0.5 * object.grasp_width_m;
    const double near_face = GraspPointInPalm(object, GraspType::kPower).z() - half_width;
    EXPECT_TRUE(half_width <= lateral || depth < near_face)
        << "half width " << half_width << ", thumb at " << lateral << " m lateral, " << depth
        << " m deep; object face at " << near_face;
    palm_plane += preshape.thumb_rotation == kThumbInPalmPlaneDeg;
  }
  // Both cases occur among the objects.
  EXPECT_GT(palm_plane, 0);
  EXPECT_LT(palm_plane, 11);
}

}  // namespace nicobench::sim
