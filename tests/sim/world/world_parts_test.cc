// Each part of the World step with its mechanism switched off behaves exactly as the
// simulator did before the parts had their own switches: the same bytes as recorded
// from that simulator (FNV-1a hashes of a scripted World run and of whole trials).
// The hashes hold for GCC with -march=x86-64-v3 at any optimisation level, and for ODE
// (other builds skip them: NICOBENCH_FINGERPRINT_BUILD); a change to
// the physics or the trial code changes them on purpose, and they are re-recorded then.
#include <gtest/gtest.h>

#include <cstdint>

#include "sim/control/hand_synergy.h"
#include "sim/generator/trial_runner.h"
#include "sim/world/world.h"

namespace nicobench::sim {
namespace {

// Why a fingerprint comparison is skipped (NICOBENCH_FINGERPRINT_BUILD, set by CMake).
constexpr const char* kNotTheFingerprintBuild =
    "the fingerprints were recorded by GCC with -march=x86-64-v3; this build's floating "
    "point differs in the last bits";

std::uint64_t Fnv(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= 1099511628211ull;
  }
  return h;
}
constexpr std::uint64_t kFnvBasis = 1469598103934665603ull;

std::uint64_t HashFrames(const TrialResult& r) {
  return Fnv(kFnvBasis, r.frames.data(), r.frames.size() * sizeof(float));
}

// A reach with the hand closing over a small cube, 3 s of steps.
std::uint64_t ScriptedRun(const WorldOptions& options) {
  World world(DefaultRobotModel(), options);
  const ObjectSpec& object = ObjectByName("cube_small");
  world.Reset(HomeConfiguration(), FingerTargets(SynergyFor(HandConfiguration::kOpen)));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.28, -0.12, Table().top_height_m + object.rest_height_m);
  world.PlaceObject(object, X);
  World::SeedOdeRandom(7);
  ArmVector target;
  target << 0.3, 0.6, -0.2, -1.2, 0.4, 0.3;
  const FingerVector closed = FingerTargets(SynergyFor(HandConfiguration::kPower));
  std::uint64_t h = kFnvBasis;
  for (int i = 0; i < 360; ++i) {
    const double s = std::min(1.0, i / 240.0);
    world.SetArmTargets(HomeConfiguration() + s * (target - HomeConfiguration()),
                        (target - HomeConfiguration()) / 2.0);
    world.SetFingerTargets(s * closed);
    world.Step();
    const ArmVector q = world.arm_q();
    const FingerVector f = world.finger_q();
    const Eigen::Vector3d p = world.ObjectPose().translation();
    h = Fnv(h, q.data(), sizeof(double) * kNumArmJoints);
    h = Fnv(h, f.data(), sizeof(double) * kNumFingerJoints);
    h = Fnv(h, p.data(), sizeof(double) * 3);
  }
  return h;
}

WorldOptions ServoOff() {
  WorldOptions o;
  o.servo = false;
  return o;
}

TEST(WorldParts, IdealServoGivesThePreviousWorld) {
  if (!NICOBENCH_FINGERPRINT_BUILD) GTEST_SKIP() << kNotTheFingerprintBuild;
  EXPECT_EQ(ScriptedRun(ServoOff()), 17891657721207428275ull);
}

TEST(WorldParts, GravityCompensationOffGivesThePreviousWorld) {
  WorldOptions o = ServoOff();
  o.gravity_compensation = false;
  if (!NICOBENCH_FINGERPRINT_BUILD) GTEST_SKIP() << kNotTheFingerprintBuild;
  EXPECT_EQ(ScriptedRun(o), 13689785996328112322ull);
}

TEST(WorldParts, DynamixelServoChangesTheMotion) {
  EXPECT_NE(ScriptedRun(WorldOptions{}), ScriptedRun(ServoOff()));
}

TrialRunnerOptions Previous() {
  TrialRunnerOptions o;
  o.simulator = AllMechanismsOff();
  return o;
}

// Servo and sensor off: the log of the first trials of seed 0, byte for byte.
TEST(WorldParts, ServoAndSensorOffLogThePreviousTrials) {
  TrialRunner runner(DefaultRobotModel(), Previous());
  const std::uint64_t expected[3] = {7206443445300394849ull, 12699362543591780034ull,
                                     586752658170095650ull};
  const std::int64_t lengths[3] = {288, 335, 332};
  for (int t = 0; t < 3; ++t) {
    const TrialResult r = runner.Run(0, t);
    EXPECT_EQ(r.length(), lengths[t]) << t;
    if (NICOBENCH_FINGERPRINT_BUILD) {
      EXPECT_EQ(HashFrames(r), expected[t]) << t;
    }
  }
  if (!NICOBENCH_FINGERPRINT_BUILD) GTEST_SKIP() << kNotTheFingerprintBuild;
}

// Gravity compensation off and grasp assist off, each alone (with the servo and sensor
// off): one attempt of trial 1 (an Eat) as before; without the assist it drops the object.
TEST(WorldParts, GravityCompensationAndGraspAssistOffLogThePreviousAttempt) {
  for (int variant = 0; variant < 2; ++variant) {
    TrialRunnerOptions o = Previous();
    if (variant == 0) o.world.gravity_compensation = false;
    if (variant == 1) o.world.grasp_assist = false;
    TrialRunner runner(DefaultRobotModel(), o);
    const TrialPlan plan = PlanTrial(0, 1, 0, AllObjects(), runner.region());
    TrialResult r;
    const AttemptOutcome outcome = runner.RunAttempt(plan, &r);
    if (variant == 0) {
      EXPECT_EQ(outcome.failure, FailureCause::kNone) << outcome.reason;
      EXPECT_EQ(r.length(), 335);
      if (NICOBENCH_FINGERPRINT_BUILD) {
        EXPECT_EQ(HashFrames(r), 14114251064396601362ull);
      }
    } else {
      EXPECT_EQ(outcome.failure, FailureCause::kObjectDropped) << outcome.reason;
      EXPECT_EQ(r.length(), 259);
      if (NICOBENCH_FINGERPRINT_BUILD) {
        EXPECT_EQ(HashFrames(r), 7904480828761029614ull);
      }
    }
  }
  if (!NICOBENCH_FINGERPRINT_BUILD) GTEST_SKIP() << kNotTheFingerprintBuild;
}

}  // namespace
}  // namespace nicobench::sim
