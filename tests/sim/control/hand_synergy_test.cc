#include "sim/control/hand_synergy.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/common/check.h"
#include "sim/model/kinematics.h"

namespace nicobench::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The coupling table of shared/nico-kinematics.md, joint by joint.
TEST(HandSynergy, ReproducesTheCouplingTableExactly) {
  for (double r : {-50.0, -10.0, 20.0, 70.0}) {
    for (double c : {-60.0, -33.0, 0.0}) {
      for (double i : {0.0, 17.5, 60.0}) {
        for (double f : {0.0, 42.0, 60.0}) {
          const FingerVector q = FingerTargets(Synergy{r, c, i, f}) / kDeg;
          EXPECT_DOUBLE_EQ(q[0], r);                               // r_thumb_1 = s
          EXPECT_DOUBLE_EQ(q[1], c);                               // r_thumb_2 = s
          EXPECT_DOUBLE_EQ(q[2], c / 4);                           // r_thumb_3 = s / 4
          EXPECT_DOUBLE_EQ(q[3], c / 4);                           // r_thumb_4 = s / 4
          for (int k = 4; k < 7; ++k) EXPECT_DOUBLE_EQ(q[k], i);   // index_1..3
          for (int k = 7; k < 13; ++k) EXPECT_DOUBLE_EQ(q[k], f);  // middle, pinky
        }
      }
    }
  }
}

TEST(HandSynergy, OutOfRangeValuesAreRejectedByName) {
  auto error = [](const Synergy& s) -> std::string {
    try {
      FingerTargets(s);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error({71, 0, 0, 0}).find("thumb_rotation"), std::string::npos);
  EXPECT_NE(error({20, 1, 0, 0}).find("thumb_curl"), std::string::npos);
  EXPECT_NE(error({20, 0, -1, 0}).find("index_closure"), std::string::npos);
  EXPECT_NE(error({20, 0, 0, NAN}).find("finger_closure"), std::string::npos);
  EXPECT_EQ(ClampSynergy({100, 5, -3, 61}), (Synergy{70, 0, 0, 60}));
}

TEST(HandSynergy, NamedConfigurationsAreValidAndDistinct) {
  const RobotModel& model = DefaultRobotModel();
  for (int a = 0; a < kNumHandConfigurations; ++a) {
    const auto config = static_cast<HandConfiguration>(a);
    const FingerVector q = FingerTargets(SynergyFor(config));
    EXPECT_TRUE((q.array() >= model.finger_lower().array() - 1e-12).all())
        << HandConfigurationName(config);
    EXPECT_TRUE((q.array() <= model.finger_upper().array() + 1e-12).all())
        << HandConfigurationName(config);
    for (int b = 0; b < a; ++b) {
      EXPECT_NE(SynergyFor(config), SynergyFor(static_cast<HandConfiguration>(b)));
    }
  }
  EXPECT_EQ(SynergyFor(HandConfiguration::kOpen), (Synergy{20, 0, 0, 0}));  // the default
  EXPECT_EQ(HandConfigurationName(HandConfiguration::kPrecision), "precision");
}

TEST(HandSynergy, InterpolateBlendsLinearly) {
  const Synergy a = SynergyFor(HandConfiguration::kOpen), b = SynergyFor(HandConfiguration::kPower);
  EXPECT_EQ(Interpolate(a, b, 0), a);
  EXPECT_EQ(Interpolate(a, b, 1), b);
  EXPECT_EQ(Interpolate(a, b, 2), b);
  EXPECT_DOUBLE_EQ(Interpolate(a, b, 0.5).index_closure, 0.5 * (a.index_closure + b.index_closure));
}

// Geometry of the grasps on the model: the precision grasp brings the thumb and index
// tips together in front of the palm; the power grasp curls every finger tip in front.
TEST(HandSynergy, GraspGeometryOnTheModel) {
  const RobotModel& model = DefaultRobotModel();
  const ArmVector q = ArmVector::Zero();
  auto in_palm = [&](const FingerVector& f, Tcp tcp) {
    return (TcpPose(model, q, f, Tcp::kPalm).inverse() * TcpPose(model, q, f, tcp).translation())
        .eval();
  };
  // Closing towards kPrecision (which squeezes past contact) the tips meet within 4 mm.
  double closest = 1.0;
  for (double t = 0; t <= 1.0; t += 0.01) {
    const FingerVector f = FingerTargets(Interpolate(SynergyFor(HandConfiguration::kOpen),
                                                     SynergyFor(HandConfiguration::kPrecision), t));
    closest = std::min(closest, (in_palm(f, Tcp::kThumbTip) - in_palm(f, Tcp::kIndexTip)).norm());
  }
  EXPECT_LT(closest, 0.004);
  const FingerVector precision = FingerTargets(SynergyFor(HandConfiguration::kPrecision));
  EXPECT_GT(in_palm(precision, Tcp::kIndexTip).z(), 0.02);
  const FingerVector power = FingerTargets(SynergyFor(HandConfiguration::kPower));
  for (Tcp tip : {Tcp::kIndexTip, Tcp::kMiddleTip, Tcp::kPinkyTip}) {
    EXPECT_GT(in_palm(power, tip).z(), 0.015) << TcpName(tip);
  }
  // Open hand: fingers straight, tips beyond the palm and not in front of it.
  const FingerVector open = FingerTargets(SynergyFor(HandConfiguration::kOpen));
  EXPECT_GT(in_palm(open, Tcp::kMiddleTip).x(), 0.06);
  EXPECT_LT(in_palm(open, Tcp::kMiddleTip).z(), 0.0);
  // Point: the index is straight while the others are curled.
  const FingerVector point = FingerTargets(SynergyFor(HandConfiguration::kPoint));
  EXPECT_GT(in_palm(point, Tcp::kIndexTip).x(), 0.06);
  EXPECT_LT(in_palm(point, Tcp::kMiddleTip).x(), 0.03);
}

}  // namespace
}  // namespace nicobench::sim
