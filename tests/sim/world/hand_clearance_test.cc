// The hand's height above a plane: the exact lowest point of its primitives against points
// sampled on their surfaces, the plane offset, and the precision pinch's clearance of the
// table at a steep and a shallow palm tilt.
#include "sim/world/hand_clearance.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/control/hand_synergy.h"
#include "sim/control/ik.h"
#include "sim/model/kinematics.h"
#include "sim/world/grasp.h"
#include "sim/world/objects.h"
#include "sim/world/scenario.h"

namespace nicobench::sim {
namespace {

// The lowest of many points on the surface of every hand primitive.
double SampledLowest(const RobotModel& model, const ArmVector& q_arm,
                     const FingerVector& q_finger) {
  const std::vector<Eigen::Isometry3d> X_WL = LinkPoses(model, q_arm, q_finger);
  double lowest = std::numeric_limits<double>::infinity();
  constexpr int kN = 24;
  for (int link : HandLinks(model)) {
    for (const CollisionPrimitive& c : model.links()[static_cast<std::size_t>(link)].collisions) {
      const Eigen::Isometry3d X = X_WL[static_cast<std::size_t>(link)] * c.X_LG;
      for (int i = 0; i <= kN; ++i) {
        for (int j = 0; j < 2 * kN; ++j) {
          const double u = static_cast<double>(i) / kN, phi = M_PI * j / kN;
          const double theta = M_PI * u;  // polar angle on a sphere
          const Eigen::Vector3d dir(std::sin(theta) * std::cos(phi),
                                    std::sin(theta) * std::sin(phi), std::cos(theta));
          Eigen::Vector3d p = Eigen::Vector3d::Zero();
          switch (c.shape) {
            case ShapeType::kSphere:
              p = c.size.x() * dir;
              break;
            case ShapeType::kCapsule:  // a sphere swept between the cap centres
              p = c.size.x() * dir + Eigen::Vector3d(0, 0, (u - 0.5) * c.size.y());
              for (double e : {-0.5, 0.5})
                lowest = std::min(
                    lowest, (X * (c.size.x() * dir + Eigen::Vector3d(0, 0, e * c.size.y()))).z());
              break;
            case ShapeType::kCylinder:  // the two rims
              p = Eigen::Vector3d(c.size.x() * std::cos(phi), c.size.x() * std::sin(phi),
                                  (u < 0.5 ? -0.5 : 0.5) * c.size.y());
              break;
            case ShapeType::kBox:  // the corners and edge points
              p = 0.5 * Eigen::Vector3d((j & 1 ? 1 : -1) * c.size.x(),
                                        (j & 2 ? 1 : -1) * c.size.y(),
                                        (j & 4 ? 1 : -1) * c.size.z());
              break;
          }
          lowest = std::min(lowest, (X * p).z());
        }
      }
    }
  }
  return lowest;
}

TEST(HandClearanceTest, LowestPointMatchesSampledSurfaces) {
  const RobotModel& model = DefaultRobotModel();
  const FingerVector fingers[] = {FingerTargets(SynergyFor(HandConfiguration::kOpen)),
                                  FingerTargets(SynergyFor(HandConfiguration::kPower)),
                                  FingerTargets(Synergy{20.0, 0.0, 0.0, 55.0})};
  for (const ArmVector& q : {HomeConfiguration(), ArmVector::Zero().eval(),
                             (ArmVector() << 0.3, 0.6, -0.4, 1.2, 0.5, -0.3).finished()}) {
    for (const FingerVector& f : fingers) {
      const double exact = HandHeightAbovePlane(DefaultRobotModel(), q, f, 0.0);
      const double sampled = SampledLowest(model, q, f);
      // Exact is the infimum: never above a surface point, and within the sampling's
      // angular step (pi/24 on radii of a few millimetres) below the lowest sample.
      EXPECT_LE(exact, sampled + 1e-12);
      EXPECT_GT(exact, sampled - 2e-4);
      EXPECT_NEAR(HandHeightAbovePlane(model, q, f, 0.25), exact - 0.25, 1e-12);
    }
  }
}

// The precision hand as it arrives (thumb abducted, curled other fingers) with the pinch
// site of the small disc, 6 mm above the table: from above (palm tilted 90 deg) the hand
// clears the table, tilted 30 deg its little finger lies below the table top.
TEST(HandClearanceTest, ShallowPinchOfAFlatObjectReachesIntoTheTable) {
  const RobotModel& model = DefaultRobotModel();
  const ObjectSpec& disc = ObjectByName("disc_small");
  const FingerVector arriving = FingerTargets(Synergy{20.0, 0.0, 0.0, 55.0});
  IkOptions ik;
  ik.free_rotation_about_z = true;
  int compared = 0;
  for (double x : {0.22, 0.28, 0.34}) {
    for (double y : {-0.28, -0.20, -0.12, -0.04}) {
      const Eigen::Vector3d site(x, y, Table().top_height_m + disc.rest_height_m);
      double height[2] = {0, 0};
      bool converged = true;
      const double tilts[2] = {90.0, 30.0};
      for (int k = 0; k < 2; ++k) {
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.linear() = TiltedPalm(tilts[k]);
        X.translation() = site - X.linear() * kOriginalPinchPointInPalm;
        const IkResult r = SolveIk(model, X, HomeConfiguration(), ik);
        converged = converged && r.converged;
        height[k] = HandHeightAbovePlane(model, r.q, arriving, Table().top_height_m);
      }
      if (!converged) continue;
      ++compared;
      EXPECT_GT(height[0], 0.0) << x << " " << y;
      EXPECT_LT(height[1], -0.005) << x << " " << y;
    }
  }
  EXPECT_GE(compared, 2);
}

}  // namespace
}  // namespace nicobench::sim
