// The pinch_spin geometry: an object's horizontal long axis, the clearance of its approach
// from the fingers outside the pinch (against a hand computation), and the spin chosen for
// the dumbbell (its balls kept off the curled middle and little fingers).
#include "sim/world/grasp_spin.h"

#include <gtest/gtest.h>

#include <cmath>

#include "sim/control/action_context.h"
#include "sim/control/hand_synergy.h"
#include "sim/model/kinematics.h"
#include "sim/world/grasp.h"

namespace nicobench::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The precision hand as it arrives with pinch_aim off: thumb abducted, index open, the
// middle and little fingers curled.
FingerVector ArrivingPrecisionHand() {
  return FingerTargets(GraspPreshape(GraspKind::kPrecision, PinchAimOptions{}));
}

// The object frame's rotation in the palm frame for a bar lying at `angle_deg` from the
// palm's x axis (towards +y, the little finger's side) in the palm plane.
Eigen::Matrix3d InPlane(double angle_deg) {
  return Eigen::AngleAxisd(angle_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}

TEST(GraspSpinTest, OnlyTheElongatedObjectsHaveALongAxis) {
  for (const ObjectSpec& object : AllObjects()) {
    const std::optional<Eigen::Vector3d> axis = HorizontalLongAxis(object);
    const bool elongated = object.name == "irregular_dumbbell" ||
                           object.name == "irregular_lshape" || object.name == "irregular_tblock";
    ASSERT_EQ(axis.has_value(), elongated) << object.name;
    if (!axis) continue;
    // All three are built along their x axis.
    EXPECT_NEAR(std::abs(axis->x()), 1.0, 1e-9) << object.name;
    EXPECT_EQ(axis->z(), 0.0);
  }
  // A dumbbell turned by 30 deg about z has its axis turned with it.
  ObjectSpec turned = ObjectByName("irregular_dumbbell");
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(30 * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  turned.inertia = R * turned.inertia * R.transpose();
  const Eigen::Vector3d axis = *HorizontalLongAxis(turned);
  EXPECT_NEAR(std::abs(axis.dot(R.col(0))), 1.0, 1e-9);
}

// A single ball: the clearance is the distance from the ball's swept path to the nearest
// middle or little finger capsule axis, less both radii, computed here point by point.
TEST(GraspSpinTest, ClearanceOfABallMatchesTheCapsuleDistance) {
  const RobotModel& model = DefaultRobotModel();
  ObjectSpec ball;
  ball.name = "ball";
  CollisionPrimitive sphere;
  sphere.shape = ShapeType::kSphere;
  sphere.size = Eigen::Vector3d(0.012, 0.0, 0.0);
  ball.primitives = {sphere};
  const FingerVector hand = ArrivingPrecisionHand();
  const auto X_WL = LinkPoses(model, ArmVector::Zero(), hand);
  const Eigen::Isometry3d X_TW = TcpPose(model, X_WL, Tcp::kPalm).inverse();
  for (const Eigen::Vector3d& p_TO :
       {Eigen::Vector3d(0.043, -0.015, 0.030), Eigen::Vector3d(0.020, 0.010, 0.030),
        Eigen::Vector3d(0.015, 0.016, 0.045)}) {
    double expected = 1e9;
    for (const char* name : {"r_middle_proximal", "r_middle_middle", "r_middle_distal",
                             "r_pinky_proximal", "r_pinky_middle", "r_pinky_distal"}) {
      const int link = model.LinkIndex(name);
      for (const CollisionPrimitive& c : model.links()[static_cast<std::size_t>(link)].collisions) {
        const Eigen::Isometry3d X_TG = X_TW * X_WL[static_cast<std::size_t>(link)] * c.X_LG;
        const Eigen::Vector3d a = X_TG * Eigen::Vector3d(0, 0, -0.5 * c.size.y());
        const Eigen::Vector3d b = X_TG * Eigen::Vector3d(0, 0, 0.5 * c.size.y());
        // The ball's centre moves along z_T from p_TO to p_TO + 5 cm: fine steps of both.
        for (int i = 0; i <= 500; ++i) {
          const Eigen::Vector3d centre = p_TO + Eigen::Vector3d(0, 0, 0.05 * i / 500);
          const double t = std::clamp((centre - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
          expected = std::min(expected, (a + t * (b - a) - centre).norm() - c.size.x() - 0.012);
        }
      }
    }
    const double clearance =
        ApproachClearance(model, hand, ball, p_TO, Eigen::Matrix3d::Identity(), 0.05);
    EXPECT_NEAR(clearance, expected, 1e-4) << p_TO.transpose();
  }
}

// The dumbbell pinched at the pinch site (43, -15, 30) mm: its balls lie 32 mm either side
// along the bar. Curled, the middle and little fingers fill x 5..35 mm, y -6.5..22.5 mm,
// up to 29 mm in front of the palm, and a ball's near side lies 16 mm in front of the palm
// (30 - 16): a bar at -45 deg puts one ball's centre at (20, 8) mm, over the middle
// finger; at +45 deg the balls sit at (20, -38) and (66, 8) mm, beside the thumb and
// beyond the curled fingers' tips, at least a ball radius from both.
TEST(GraspSpinTest, TheDumbbellsBallsMissTheCurledFingersOnOneDiagonal) {
  const RobotModel& model = DefaultRobotModel();
  const ObjectSpec& dumbbell = ObjectByName("irregular_dumbbell");
  const FingerVector hand = ArrivingPrecisionHand();
  const Eigen::Vector3d site = kOriginalPinchPointInPalm;
  EXPECT_LT(ApproachClearance(model, hand, dumbbell, site, InPlane(-45), 0.05), -0.010);
  EXPECT_GT(ApproachClearance(model, hand, dumbbell, site, InPlane(45), 0.05), 0.010);
  // The bar along the fingers (0 deg) or across them (90 deg): the far ball grazes the
  // curled middle finger (measured in the replay: 3 of 30 and 0 of 12 timeouts).
  EXPECT_LT(ApproachClearance(model, hand, dumbbell, site, InPlane(0), 0.05), 0.0);
  // A ball is symmetric under a half turn about z: so is the clearance.
  EXPECT_NEAR(ApproachClearance(model, hand, dumbbell, site, InPlane(45), 0.05),
              ApproachClearance(model, hand, dumbbell, site, InPlane(225), 0.05), 1e-9);
}

// The chosen spin: the palm facing down (the bar in its plane), the free IK's spin leaving
// the dumbbell at -10 deg to the palm's x axis, where the far ball grazes the middle
// finger. A turn t of the palm about its normal puts the bar at -10 - t; the window's
// turns (-30..30 deg) give -40..20 deg. Every candidate clears, keeps the normal, and the
// first is the clearest turn of the window (computed here over all its turns).
TEST(GraspSpinTest, CandidatesTurnTheBarOffTheCurledFingers) {
  const RobotModel& model = DefaultRobotModel();
  const ObjectSpec& dumbbell = ObjectByName("irregular_dumbbell");
  const FingerVector hand = ArrivingPrecisionHand();
  const Eigen::Vector3d site = kOriginalPinchPointInPalm;
  const Eigen::Matrix3d R_free = TiltedPalm(90.0);
  const Eigen::Matrix3d R_WO = R_free * InPlane(-10);
  ASSERT_LT(ApproachClearance(model, hand, dumbbell, site, InPlane(-10), 0.05), 0.0);
  double best = -1e9, best_angle = 0.0;
  for (double turn = -kPinchSpinWindowDeg; turn <= kPinchSpinWindowDeg; turn += kPinchSpinStepDeg) {
    const double c = ApproachClearance(model, hand, dumbbell, site, InPlane(-10 - turn), 0.05);
    if (c > best) best = c, best_angle = -10 - turn;
  }
  const std::vector<Eigen::Matrix3d> spins =
      PinchSpinCandidates(model, hand, dumbbell, R_WO, site, R_free, 0.05);
  ASSERT_FALSE(spins.empty());
  double previous = 1e9;
  for (const Eigen::Matrix3d& R : spins) {
    EXPECT_NEAR(R.col(2).dot(R_free.col(2)), 1.0, 1e-12);
    const Eigen::Matrix3d R_TO = R.transpose() * R_WO;
    const double clearance = ApproachClearance(model, hand, dumbbell, site, R_TO, 0.05);
    EXPECT_GT(clearance, 0.0);
    EXPECT_LE(clearance, previous + 1e-12);
    previous = clearance;
    // Turned towards the clear diagonal: the bar at a positive angle.
    EXPECT_GT(std::atan2(R_TO(1, 0), R_TO(0, 0)) / kDeg, 0.0);
  }
  const Eigen::Matrix3d R_TO_first = spins.front().transpose() * R_WO;
  EXPECT_NEAR(ApproachClearance(model, hand, dumbbell, site, R_TO_first, 0.05), best, 1e-12);
  EXPECT_NEAR(std::atan2(R_TO_first(1, 0), R_TO_first(0, 0)) / kDeg, best_angle, 1e-6);
  // Turned the other way, the bar at -40 deg: no candidate clears.
  EXPECT_TRUE(PinchSpinCandidates(model, hand, dumbbell, R_free * InPlane(-45), site, R_free, 0.05)
                  .empty());
}

}  // namespace
}  // namespace nicobench::sim
