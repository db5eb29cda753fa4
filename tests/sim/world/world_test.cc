#include "sim/world/world.h"

#include <gtest/gtest.h>

#include <cmath>
#include <thread>

#include "core/common/check.h"
#include "sim/control/hand_synergy.h"
#include "sim/model/kinematics.h"
#include "sim/world/joint_servo.h"

namespace nicobench::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;
// Documented tracking tolerances (see README / world.h): holding a pose, and following a
// smooth trajectory (0.25 rad amplitude, 2 s period) with velocity feed-forward (ideal servo).
constexpr double kHoldToleranceRad = 1.0 * kDeg;
constexpr double kTrackToleranceRad = 2.0 * kDeg;
constexpr double kFingerTrackToleranceRad = 3.0 * kDeg;

FingerVector Open() { return FingerTargets(SynergyFor(HandConfiguration::kOpen)); }

Eigen::Isometry3d OnTable(const ObjectSpec& object, double x, double y) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, Table().top_height_m + object.rest_height_m);
  return X;
}

TEST(World, RejectsAStepThatDoesNotDivideTheFrame) {
  WorldOptions options;
  options.step_size_s = 0.01;
  try {
    World world(DefaultRobotModel(), options);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("step_size_s"), std::string::npos);
  }
  // 1/120 s (the default) is 2 steps per 60 Hz frame.
  World world(DefaultRobotModel());
  EXPECT_DOUBLE_EQ(world.step_size(), 1.0 / 120.0);
}

TEST(World, ResetPutsTheBodiesWhereKinematicsSays) {
  const RobotModel& model = DefaultRobotModel();
  World world(model);
  ArmVector q = HomeConfiguration();
  q += (ArmVector() << 0.1, -0.05, 0.2, 0.1, -0.3, 0.1).finished();
  const FingerVector f = FingerTargets(SynergyFor(HandConfiguration::kPrecision));
  world.Reset(q, f);
  EXPECT_LT((world.arm_q() - q).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((world.finger_q() - f).cwiseAbs().maxCoeff(), 1e-9);
  const auto X_WL = LinkPoses(model, q, f);
  for (int l = 0; l < model.num_links(); ++l) {
    EXPECT_TRUE(world.LinkPose(l).isApprox(X_WL[l], 1e-9)) << model.links()[l].name;
  }
  for (int t = 0; t < kNumTcps; ++t) {
    EXPECT_TRUE(world.TcpPose(static_cast<Tcp>(t))
                    .isApprox(TcpPose(model, q, f, static_cast<Tcp>(t)), 1e-9));
  }
  EXPECT_EQ(world.time(), 0.0);
  EXPECT_FALSE(world.has_object());
}

TEST(World, HoldsAPoseForTenSecondsWithoutNanOrDrift) {
  const RobotModel& model = DefaultRobotModel();
  World world(model);
  World::SeedOdeRandom(1);
  const ArmVector q = HomeConfiguration();
  const FingerVector f = FingerTargets(SynergyFor(HandConfiguration::kPower));
  world.Reset(q, f);
  const Eigen::Vector3d p0 = world.TcpPose(Tcp::kPalm).translation();
  double max_arm = 0, max_finger = 0;
  const int steps = static_cast<int>(std::lround(10.0 / world.step_size()));
  for (int i = 0; i < steps; ++i) {
    world.Step();
    max_arm = std::max(max_arm, (world.arm_q() - q).cwiseAbs().maxCoeff());
    max_finger = std::max(max_finger, (world.finger_q() - f).cwiseAbs().maxCoeff());
  }
  EXPECT_FALSE(world.faulted()) << world.fault().reason;
  EXPECT_TRUE(world.arm_q().allFinite());
  EXPECT_NEAR(world.time(), 10.0, 1e-9);
  EXPECT_LT(max_arm, kHoldToleranceRad);
  EXPECT_LT(max_finger, kHoldToleranceRad);
  // No drift: the palm is where it started (within 5 mm, i.e. the hold tolerance at 0.3 m).
  EXPECT_LT((world.TcpPose(Tcp::kPalm).translation() - p0).norm(), 5e-3);
  std::printf("hold: max arm error %.3f deg, finger %.3f deg\n", max_arm / kDeg, max_finger / kDeg);
}

struct TrackingError {
  double arm = 0.0;
  double finger = 0.0;
};

// Follows a smooth trajectory (0.25 rad amplitude, 2 s period on every arm joint, the
// hand closing and opening once per period) with velocity feed-forward.
TrackingError Track(const WorldOptions& options, double amplitude, double omega) {
  const RobotModel& model = DefaultRobotModel();
  World world(model, options);
  World::SeedOdeRandom(2);
  const ArmVector q0 = HomeConfiguration();
  world.Reset(q0, Open());
  const ArmVector phase = (ArmVector() << 0, 1, 2, 3, 4, 5).finished();
  const Synergy open = SynergyFor(HandConfiguration::kOpen);
  const Synergy power = SynergyFor(HandConfiguration::kPower);
  TrackingError e;
  const int steps = static_cast<int>(std::lround(4.0 / world.step_size()));
  for (int i = 0; i < steps; ++i) {
    const double t = world.time() + world.step_size();
    // Start from rest: the amplitude ramps in over the first 0.5 s.
    const double ramp = std::min(1.0, t / 0.5);
    ArmVector q, dq;
    for (int j = 0; j < kNumArmJoints; ++j) {
      q[j] = q0[j] + ramp * amplitude * std::sin(omega * t + phase[j]) -
             ramp * amplitude * std::sin(phase[j]);
      dq[j] = ramp * amplitude * omega * std::cos(omega * t + phase[j]);
    }
    world.SetArmTargets(q, dq);
    const double s = 0.5 - 0.5 * std::cos(omega * t);  // close and open once per period
    const FingerVector f = FingerTargets(Interpolate(open, power, s));
    world.SetFingerTargets(f);
    world.Step();
    if (t > 0.5) {
      e.arm = std::max(e.arm, (world.arm_q() - world.arm_targets()).cwiseAbs().maxCoeff());
      e.finger = std::max(e.finger, (world.finger_q() - f).cwiseAbs().maxCoeff());
    }
  }
  EXPECT_FALSE(world.faulted()) << world.fault().reason;
  return e;
}

TEST(World, IdealServoFollowsACommandedJointTrajectory) {
  WorldOptions options;
  options.servo = false;
  const TrackingError e = Track(options, 0.25, M_PI);
  EXPECT_LT(e.arm, kTrackToleranceRad);
  EXPECT_LT(e.finger, kFingerTrackToleranceRad);
  std::printf("track (ideal servo): max arm error %.3f deg, finger %.3f deg\n", e.arm / kDeg,
              e.finger / kDeg);
}

// NICO's Dynamixel servos take no feed-forward: the arm lags its target by about speed / K
// (K the small-error gain, lowest for the MX-28 wrist), the load adding to it.
TEST(World, DynamixelServoLagsTheTrajectoryByItsGain) {
  const TrackingError e = Track(WorldOptions{}, 0.25, M_PI);
  const double lag = 0.25 * M_PI / JointServo::Dynamixel(NicoArmServos()[4]).small_error_gain();
  EXPECT_GT(e.arm, 0.8 * lag);
  EXPECT_LT(e.arm, 1.8 * lag);
  EXPECT_LT(e.finger, kFingerTrackToleranceRad);
  std::printf("track (Dynamixel): max arm error %.3f deg (speed / K %.3f deg)\n", e.arm / kDeg,
              lag / kDeg);
}

// Velocity readouts integrate to the measured motion: averaged over a 60 Hz frame
// window (QuickStep's constraint correction makes single steps noisy), the joint rates
// and the TCP velocity match the finite differences of the joint angles and TCP position
// (measured joint-rate noise of QuickStep here: up to ~0.1 rad/s; body velocities are
// much cleaner).
TEST(World, VelocityReadoutsMatchFiniteDifferences) {
  const RobotModel& model = DefaultRobotModel();
  World world(model);
  World::SeedOdeRandom(3);
  world.Reset(HomeConfiguration(), Open());
  ArmVector target = HomeConfiguration();
  target[1] += 0.3;
  target[3] += 0.3;
  world.SetArmTargets(target);
  world.Step(6);
  for (int window = 0; window < 4; ++window) {
    const ArmVector q0 = world.arm_q();
    const Eigen::Vector3d p0 = world.TcpPose(Tcp::kIndexTip).translation();
    ArmVector dq_sum = ArmVector::Zero();
    Eigen::Vector3d v_sum = Eigen::Vector3d::Zero(), jv_sum = Eigen::Vector3d::Zero();
    const int n = 12;
    for (int i = 0; i < n; ++i) {
      world.Step();
      dq_sum += world.arm_dq();
      v_sum += world.TcpVelocity(Tcp::kIndexTip).linear;
      const TcpJacobian J =
          ComputeTcpJacobian(model, world.arm_q(), world.finger_q(), Tcp::kIndexTip);
      jv_sum += (J * world.arm_dq()).head<3>();
    }
    const double T = n * world.step_size();
    const ArmVector dq_fd = (world.arm_q() - q0) / T;
    const Eigen::Vector3d v_fd = (world.TcpPose(Tcp::kIndexTip).translation() - p0) / T;
    if (window == 0) {
      EXPECT_GT(dq_fd.norm(), 0.2);  // the arm really moves
    }
    EXPECT_LT((dq_sum / n - dq_fd).cwiseAbs().maxCoeff(), 0.15) << "window " << window;
    EXPECT_LT((v_sum / n - v_fd).norm(), 0.01) << "window " << window;
    EXPECT_LT((jv_sum / n - v_fd).norm(), 0.06) << "window " << window;
  }
}

TEST(World, EveryObjectRestsOnTheTable) {
  const RobotModel& model = DefaultRobotModel();
  World world(model);
  const PlacementRegion& region = ObjectRegion();
  for (const ObjectSpec& object : AllObjects()) {
    world.Reset(HomeConfiguration(), Open());
    const Eigen::Isometry3d X =
        OnTable(object, 0.5 * (region.x_min + region.x_max), 0.5 * (region.y_min + region.y_max));
    world.PlaceObject(object, X);
    world.Step(120);
    EXPECT_FALSE(world.faulted()) << object.name << ": " << world.fault().reason;
    EXPECT_TRUE(world.ObjectTouchesTable()) << object.name;
    EXPECT_LT((world.ObjectPose().translation() - X.translation()).norm(), 2e-3) << object.name;
    EXPECT_LT(world.ObjectVelocity().linear.norm(), 0.01) << object.name;
    EXPECT_FALSE(world.HandObjectContacts().any()) << object.name;
  }
}

TEST(World, TheWristTouchingTheObjectIsAHandContact) {
  const RobotModel& model = DefaultRobotModel();
  World world(model);
  world.Reset(HomeConfiguration(), Open());
  // The wrist link: between wrist_z and wrist_x, the hand's base.
  const int wrist = model.joints()[model.arm_joints()[kNumArmJoints - 1]].parent_link;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = world.LinkPose(wrist).translation();
  world.PlaceObject(ObjectByName("sphere_large"), X);
  world.Step();
  EXPECT_TRUE(world.HandObjectContacts().touches(HandPart::kWrist));
  EXPECT_TRUE(world.HandObjectContacts().any());
}

TEST(World, AFaultIsDetectedLatchedAndClearedByReset) {
  WorldOptions options;
  options.fault_max_speed = 0.05;  // any real motion counts as a "blow-up"
  World world(DefaultRobotModel(), options);
  world.Reset(HomeConfiguration(), Open());
  ArmVector target = HomeConfiguration();
  target[1] += 0.5;
  world.SetArmTargets(target);
  world.Step(60);
  ASSERT_TRUE(world.faulted());
  EXPECT_NE(world.fault().reason.find("m/s"), std::string::npos) << world.fault().reason;
  const double t = world.time();
  world.Step(10);
  EXPECT_EQ(world.time(), t);  // no further steps
  world.Reset(HomeConfiguration(), Open());
  EXPECT_FALSE(world.faulted());
}

// A short scripted trial: reach towards an object and push it.
struct TrialResult {
  ArmVector q;
  Eigen::Vector3d p_object;
  bool faulted;
};

TrialResult RunTrial(World& world, std::uint64_t seed) {
  World::SeedOdeRandom(seed);
  world.Reset(HomeConfiguration(), Open());
  const ObjectSpec& cube = ObjectByName("cube_medium");
  world.PlaceObject(cube, OnTable(cube, 0.30, -0.15));
  ArmVector target = HomeConfiguration();
  target[1] += 0.4;
  target[3] += 0.5;
  for (int i = 0; i < 240; ++i) {
    world.SetArmTargets(HomeConfiguration() + (i / 240.0) * (target - HomeConfiguration()));
    world.Step();
  }
  return {world.arm_q(), world.ObjectPose().translation(), world.faulted()};
}

TEST(World, SameSeedGivesBitIdenticalTrials) {
  World world(DefaultRobotModel());
  const TrialResult a = RunTrial(world, 42);
  const TrialResult b = RunTrial(world, 7);
  const TrialResult c = RunTrial(world, 42);
  EXPECT_FALSE(a.faulted);
  EXPECT_EQ(a.q, c.q);
  EXPECT_EQ(a.p_object, c.p_object);
  (void)b;
  // A fresh World gives the same trial too.
  World other(DefaultRobotModel());
  const TrialResult d = RunTrial(other, 42);
  EXPECT_EQ(a.q, d.q);
}

TEST(World, WorldsInTwoThreadsRunIndependently) {
  // Each World owns its ODE world, spaces and threading implementation; stepping two at
  // once must work (ODE's QuickStep seed is process-global, so bit-identity across
  // threads is not promised: the generator runs one World per process).
  TrialResult results[2];
  std::thread threads[2];
  for (int k = 0; k < 2; ++k) {
    threads[k] = std::thread([&results, k] {
      World world(DefaultRobotModel());
      results[k] = RunTrial(world, 42);
    });
  }
  for (auto& t : threads) t.join();
  for (const TrialResult& r : results) {
    EXPECT_FALSE(r.faulted);
    EXPECT_TRUE(r.q.allFinite());
  }
  EXPECT_LT((results[0].q - results[1].q).cwiseAbs().maxCoeff(), 0.02);
}

}  // namespace
}  // namespace nicobench::sim
