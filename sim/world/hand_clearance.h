// How far the hand stays above a horizontal surface (the table top) in a given arm and
// finger configuration, by forward kinematics of the hand's collision geometry.
//
// Grasp planning uses it to reject palm poses that would put a digit into the table:
// with the pinch site of a flat object a few millimetres above the table, a palm tilted
// only 30 deg from vertical puts the curled little finger 25 mm below the table top, and
// the hand stops there, short of the object.
#pragma once

#include <vector>

#include "sim/model/robot_model.h"

namespace nicobench::sim {

// The links of the hand, whose touch counts as the hand's (sim/world/hand_contacts.h): the
// palm, the wrist link (the hand's base) and every finger segment.
std::vector<int> HandLinks(const RobotModel& model);

// The lowest point of the hand (the palm, every finger segment and the wrist link, the
// links whose touch counts as the hand's, sim/world/hand_contacts.h) above the plane
// z_W = plane_z [m]: negative when some primitive reaches below it. Capsules, spheres,
// boxes and cylinders by their exact lowest point.
double HandHeightAbovePlane(const RobotModel& model, const ArmVector& q_arm,
                            const FingerVector& q_finger, double plane_z);

}  // namespace nicobench::sim
