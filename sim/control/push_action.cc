#include "sim/control/push_action.h"

#include <algorithm>

namespace nicobench::sim {

// push: preshape, move-to-push, push-contact, push, push-retract.
// The flat hand stands beside the object, palm facing along the push direction (to the
// robot's left, +y_W, fingers along the reach direction), closes in until it touches the
// object and pushes it 5..8 cm across the table.
ActionScript MakePushAction(const ActionContext& context) {
  ActionScript script;
  script.action = ActionKind::kPush;
  script.grasp = GraspKind::kPush;
  script.phases.push_back(PreshapePhase(context, SynergyFor(HandConfiguration::kPush)));

  const ObjectSpec& object = *context.object;
  const Eigen::Vector3d p_WO = context.X_WO.translation();
  const Eigen::Vector3d push_dir = Eigen::Vector3d::UnitY();
  const Eigen::Matrix3d R = TiltedPalm(0.0);  // palm facing +y_W: the push direction
  // Palm centre level with the object's centre, but never lower than 2.5 cm over the table.
  const double z = std::max(p_WO.z(), context.table_top_z + 0.025);
  const double standoff = object.bounding_radius_m + 0.05;
  const Eigen::Vector3d p_start(p_WO.x(), p_WO.y() - standoff, z);

  PhaseSpec approach;
  approach.label = Phase::kMoveToPush;
  approach.arm.mode = ArmGoal::Mode::kAbsolute;
  approach.arm.pose = PoseAt(
      p_start + context.plan.waypoint_jitter[1].cwiseProduct(Eigen::Vector3d(0.5, 0.5, 0.3)), R);
  approach.arm.duration = PhaseDuration(context, 1, 1.3);
  // Over the start from above, so the hand never sweeps through the object.
  approach.arm.has_via = true;
  approach.arm.via = approach.arm.pose;
  approach.arm.via.translation().z() += 0.07;
  approach.arm.via_fraction = 0.7;
  approach.hold = 0.05;
  approach.timeout = 3.0;
  script.phases.push_back(approach);

  // Slowly in until the hand touches the object (the goal lies past its centre, so the
  // contact comes before the motion ends).
  PhaseSpec contact;
  contact.label = Phase::kPushContact;
  contact.arm.mode = ArmGoal::Mode::kRelative;
  contact.arm.pose.translation() = (standoff + 0.02) * push_dir;
  contact.arm.duration = PhaseDuration(context, 2, 1.2);
  contact.exit = ExitCondition::kContact;
  contact.hold = 0.0;
  contact.timeout = 2.5;
  script.phases.push_back(contact);

  PhaseSpec push;
  push.label = Phase::kPush;
  push.arm.mode = ArmGoal::Mode::kRelative;
  push.arm.pose.translation() = (0.05 + 0.03 * context.plan.extra) * push_dir;
  push.arm.duration = PhaseDuration(context, 3, 1.0);
  push.timeout = 3.0;
  script.phases.push_back(push);

  PhaseSpec retract;
  retract.label = Phase::kPushRetract;
  retract.arm.mode = ArmGoal::Mode::kAbsolute;
  retract.arm.pose = ReadyPose(context);
  retract.arm.duration = PhaseDuration(context, 4, 1.2);
  retract.arm.arc_height_m = 0.05;
  retract.timeout = 2.8;
  script.phases.push_back(retract);
  return script;
}

}  // namespace nicobench::sim
