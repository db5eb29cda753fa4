#include "sim/world/hand_clearance.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "sim/model/kinematics.h"

namespace nicobench::sim {
namespace {

// The lowest world z of one primitive at pose X_WG.
double LowestZ(const CollisionPrimitive& c, const Eigen::Isometry3d& X_WG) {
  const Eigen::Vector3d p = X_WG.translation();
  const Eigen::Matrix3d& R = X_WG.linear();
  switch (c.shape) {
    case ShapeType::kSphere:
      return p.z() - c.size.x();
    case ShapeType::kCapsule: {
      const double half = 0.5 * c.size.y() * std::abs(R(2, 2));
      return p.z() - half - c.size.x();
    }
    case ShapeType::kCylinder: {
      // The rim's lowest point: half the length along the axis, the radius across it.
      const double axis_z = std::abs(R(2, 2));
      const double across = std::sqrt(std::max(0.0, 1.0 - axis_z * axis_z));
      return p.z() - 0.5 * c.size.y() * axis_z - c.size.x() * across;
    }
    case ShapeType::kBox:
      return p.z() - 0.5 * (std::abs(R(2, 0)) * c.size.x() + std::abs(R(2, 1)) * c.size.y() +
                            std::abs(R(2, 2)) * c.size.z());
  }
  return p.z();
}

}  // namespace

std::vector<int> HandLinks(const RobotModel& model) {
  std::vector<int> links = {model.palm_link(),
                            model.joints()[model.arm_joints()[kNumArmJoints - 1]].parent_link};
  for (int i = 0; i < kNumFingerJoints; ++i)
    links.push_back(model.joints()[model.finger_joints()[i]].child_link);
  return links;
}

double HandHeightAbovePlane(const RobotModel& model, const ArmVector& q_arm,
                            const FingerVector& q_finger, double plane_z) {
  const std::vector<Eigen::Isometry3d> X_WL = LinkPoses(model, q_arm, q_finger);
  double lowest = std::numeric_limits<double>::infinity();
  for (int link : HandLinks(model)) {
    const auto l = static_cast<std::size_t>(link);
    for (const CollisionPrimitive& c : model.links()[l].collisions)
      lowest = std::min(lowest, LowestZ(c, X_WL[l] * c.X_LG));
  }
  return lowest - plane_z;
}

}  // namespace nicobench::sim
