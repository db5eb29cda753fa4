// The palm's spin about its normal for a precision grasp of an elongated object (the
// pinch_spin mechanism, sim/README.md).
//
// The IK leaves the spin free, so the object's long axis lands at whatever angle in the
// palm the arm's redundancy gives. In the precision hand the middle and little fingers do
// not take part in the pinch and stand curled in front of the palm, next to the pinch
// site; an elongated object whose far part (a dumbbell's ball) lies over them meets them
// first on the approach along the palm normal, and the pinch closes short of the object.
// A human turns the hand to the object's axis during the reach (Jeannerod 1984, J Mot Behav
// 16:235; Stelmach, Castiello & Jeannerod 1994, J Mot Behav 26:178: the opposition space
// is oriented to the object's axis before contact). Here the spin is chosen from the
// object's geometry and the hand's kinematics: among the spins the arm can take, the one
// whose approach keeps the object farthest from the fingers outside the pinch.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "sim/model/robot_model.h"
#include "sim/world/objects.h"

namespace nicobench::sim {

// The horizontal long axis of an object in its nominal resting pose, a unit vector of its
// frame O (z = 0): the principal axis of the horizontal block of its inertia with the
// smaller moment (the mass spreads along it). nullopt when the two horizontal moments agree
// within 1 % (a round or square footprint: spheres, cubes, upright cylinders, discs; the
// tolerance is for rounding, every object of the set lies at 0 % or beyond 40 %).
std::optional<Eigen::Vector3d> HorizontalLongAxis(const ObjectSpec& object);

// The smallest distance [m] between the object's primitives and the middle and little
// finger segments (the digits outside the pinch) of the hand with finger angles q_finger,
// while the object approaches the palm along its normal from `approach_m` in front of its
// grasp pose to it: the object's frame at p_TO + s z_T, s in [0, approach_m], rotated by
// R_TO (both in the palm TCP frame). Negative: they overlap on the way. The finger capsules'
// axes are sampled every millimetre or less (the distance is then within 0.1 mm).
double ApproachClearance(const RobotModel& model, const FingerVector& q_finger,
                         const ObjectSpec& object, const Eigen::Vector3d& p_TO,
                         const Eigen::Matrix3d& R_TO, double approach_m);

// Spins tried about the palm normal, either side of the spin the free IK chose: the arm
// reaches a held orientation only within about +-15 deg of that spin at a given position
// and tilt (measured: grasp, pre-grasp and lift of the dumbbell's precision trials of seed
// 0 with the whole orientation held, in 15 deg steps), so +-30 deg covers it with margin;
// 5 deg steps are an order of magnitude finer than the bands that clear (~60 deg wide).
inline constexpr double kPinchSpinWindowDeg = 30.0;
inline constexpr double kPinchSpinStepDeg = 5.0;

// Candidate palm rotations for a precision grasp of an object with a long axis: R_free's
// normal with its spin turned by -kPinchSpinWindowDeg..+kPinchSpinWindowDeg in
// kPinchSpinStepDeg steps, those whose approach clears (ApproachClearance > 0, the object at
// X_WO's rotation, its grasp site at p_TO), most clearance first (ties: the smaller turn).
// Empty when none clears.
std::vector<Eigen::Matrix3d> PinchSpinCandidates(const RobotModel& model,
                                                 const FingerVector& q_finger,
                                                 const ObjectSpec& object,
                                                 const Eigen::Matrix3d& R_WO,
                                                 const Eigen::Vector3d& p_TO,
                                                 const Eigen::Matrix3d& R_free, double approach_m);

}  // namespace nicobench::sim
