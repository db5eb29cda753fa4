#include "sim/world/grasp_spin.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>

#include "sim/model/kinematics.h"

namespace nicobench::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

// Signed distance from p (in the primitive's own frame G) to the primitive's surface.
double SignedDistance(const CollisionPrimitive& c, const Eigen::Vector3d& p) {
  switch (c.shape) {
    case ShapeType::kSphere:
      return p.norm() - c.size.x();
    case ShapeType::kCapsule: {
      const double half = 0.5 * c.size.y();
      const Eigen::Vector3d axis_point(0.0, 0.0, std::clamp(p.z(), -half, half));
      return (p - axis_point).norm() - c.size.x();
    }
    case ShapeType::kCylinder: {
      const Eigen::Vector2d q(std::hypot(p.x(), p.y()) - c.size.x(),
                              std::abs(p.z()) - 0.5 * c.size.y());
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
    case ShapeType::kBox: {
      const Eigen::Vector3d q = p.cwiseAbs() - 0.5 * c.size;
      return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
    }
  }
  return std::numeric_limits<double>::infinity();
}

// The links of the middle and little fingers: finger joints 7..12 in vocabulary order
// (thumb 0-3, index 4-6, middle 7-9, pinky 10-12; sim/control/hand_synergy.h).
std::vector<int> FingersOutsideThePinch(const RobotModel& model) {
  std::vector<int> links;
  for (int i = 7; i < kNumFingerJoints; ++i)
    links.push_back(model.joints()[model.finger_joints()[i]].child_link);
  return links;
}

}  // namespace

std::optional<Eigen::Vector3d> HorizontalLongAxis(const ObjectSpec& object) {
  const Eigen::Matrix2d horizontal = object.inertia.topLeftCorner<2, 2>();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(horizontal);
  const Eigen::Vector2d moments = eigen.eigenvalues();  // ascending
  if (moments[1] <= 0.0 || moments[1] - moments[0] <= 0.01 * moments[1]) return std::nullopt;
  const Eigen::Vector2d axis = eigen.eigenvectors().col(0);
  return Eigen::Vector3d(axis.x(), axis.y(), 0.0).normalized();
}

double ApproachClearance(const RobotModel& model, const FingerVector& q_finger,
                         const ObjectSpec& object, const Eigen::Vector3d& p_TO,
                         const Eigen::Matrix3d& R_TO, double approach_m) {
  // Points on the axes of the finger capsules (palm frame), at most 1 mm apart.
  const std::vector<Eigen::Isometry3d> X_WL = LinkPoses(model, ArmVector::Zero(), q_finger);
  const Eigen::Isometry3d X_TW = TcpPose(model, X_WL, Tcp::kPalm).inverse();
  std::vector<Eigen::Vector3d> points_T;
  std::vector<double> radii;
  for (int i : FingersOutsideThePinch(model)) {
    const Link& link = model.links()[static_cast<std::size_t>(i)];
    for (const CollisionPrimitive& capsule : link.collisions) {
      if (capsule.shape != ShapeType::kCapsule) continue;
      const Eigen::Isometry3d X_TG = X_TW * X_WL[static_cast<std::size_t>(i)] * capsule.X_LG;
      const double half = 0.5 * capsule.size.y();
      const int steps = std::max(1, static_cast<int>(std::ceil(2.0 * half / 1e-3)));
      for (int a = 0; a <= steps; ++a) {
        points_T.push_back(X_TG * Eigen::Vector3d(0.0, 0.0, -half + 2.0 * half * a / steps));
        radii.push_back(capsule.size.x());
      }
    }
  }
  // The object's primitives seen from the palm: X_GT = X_GO X_OT, the approach moving O
  // along z_T, in steps of at most 1 mm.
  std::vector<Eigen::Isometry3d> X_GO;
  for (const CollisionPrimitive& part : object.primitives) X_GO.push_back(part.X_LG.inverse());
  const int approach_steps = std::max(1, static_cast<int>(std::ceil(approach_m / 1e-3)));
  double clearance = std::numeric_limits<double>::infinity();
  for (int s = 0; s <= approach_steps; ++s) {
    const Eigen::Vector3d p_TO_s =
        p_TO + Eigen::Vector3d(0.0, 0.0, approach_m * s / approach_steps);
    for (std::size_t k = 0; k < points_T.size(); ++k) {
      const Eigen::Vector3d p_O = R_TO.transpose() * (points_T[k] - p_TO_s);
      for (std::size_t g = 0; g < X_GO.size(); ++g) {
        clearance =
            std::min(clearance, SignedDistance(object.primitives[g], X_GO[g] * p_O) - radii[k]);
      }
    }
  }
  return clearance;
}

std::vector<Eigen::Matrix3d> PinchSpinCandidates(const RobotModel& model,
                                                 const FingerVector& q_finger,
                                                 const ObjectSpec& object,
                                                 const Eigen::Matrix3d& R_WO,
                                                 const Eigen::Vector3d& p_TO,
                                                 const Eigen::Matrix3d& R_free, double approach_m) {
  struct Candidate {
    double clearance;
    double turn_deg;
    Eigen::Matrix3d R;
  };
  std::vector<Candidate> clear;
  const int steps = static_cast<int>(std::lround(kPinchSpinWindowDeg / kPinchSpinStepDeg));
  for (int k = -steps; k <= steps; ++k) {
    const double turn_deg = k * kPinchSpinStepDeg;
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(turn_deg * kDegToRad, R_free.col(2)).toRotationMatrix() * R_free;
    const double clearance =
        ApproachClearance(model, q_finger, object, p_TO, R.transpose() * R_WO, approach_m);
    if (clearance > 0.0) clear.push_back({clearance, turn_deg, R});
  }
  std::stable_sort(clear.begin(), clear.end(), [](const Candidate& a, const Candidate& b) {
    if (a.clearance != b.clearance) return a.clearance > b.clearance;
    return std::abs(a.turn_deg) < std::abs(b.turn_deg);
  });
  std::vector<Eigen::Matrix3d> rotations;
  for (const Candidate& c : clear) rotations.push_back(c.R);
  return rotations;
}

}  // namespace nicobench::sim
