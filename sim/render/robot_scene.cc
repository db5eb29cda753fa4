#include "sim/render/robot_scene.h"

#include "core/common/check.h"
#include "sim/model/kinematics.h"
#include "sim/world/world.h"

namespace nicobench::render {
namespace {

// A primitive of the model (full box extents, (radius, length) for round ones) at X_WG.
Primitive FromCollision(const sim::CollisionPrimitive& c, const Eigen::Isometry3d& X_WG, Rgb colour,
                        std::string tag) {
  switch (c.shape) {
    case sim::ShapeType::kBox:
      return Primitive::Box(0.5 * c.size, X_WG, colour, std::move(tag));
    case sim::ShapeType::kSphere:
      return Primitive::Sphere(c.size.x(), X_WG, colour, std::move(tag));
    case sim::ShapeType::kCapsule:
      return Primitive::Capsule(c.size.x(), c.size.y(), X_WG, colour, std::move(tag));
    case sim::ShapeType::kCylinder:
      return Primitive::Cylinder(c.size.x(), c.size.y(), X_WG, colour, std::move(tag));
  }
  throw InternalError("robot scene: unknown primitive shape");
}

Rgb GroupColour(sim::ColourGroup group, const RobotSceneColours& colours) {
  switch (group) {
    case sim::ColourGroup::kBody:
      return colours.body;
    case sim::ColourGroup::kArm:
      return colours.arm;
    case sim::ColourGroup::kHand:
      return colours.hand;
  }
  return colours.body;
}

}  // namespace

Scene BuildRobotScene(const sim::RobotModel& model, const RobotState& state,
                      const sim::TableSpec& table, const RobotSceneOptions& options) {
  NB_THROW_UNLESS(state.q_arm.allFinite() && state.q_finger.allFinite(),
                  "robot state: joint angles: expected finite values, got q_arm ("
                      << state.q_arm.transpose() << "), q_finger (" << state.q_finger.transpose()
                      << ")");
  NB_THROW_UNLESS(state.X_WO.matrix().allFinite(),
                  "robot state: object pose: expected finite values");
  Scene scene;
  const std::vector<Eigen::Isometry3d> X_WL = sim::LinkPoses(model, state.q_arm, state.q_finger);
  for (int l = 0; l < model.num_links(); ++l) {
    const sim::Link& link = model.links()[static_cast<std::size_t>(l)];
    const Rgb colour = GroupColour(link.colour, options.colours);
    for (const sim::CollisionPrimitive& c : link.collisions) {
      scene.Add(FromCollision(c, X_WL[static_cast<std::size_t>(l)] * c.X_LG, colour, link.name));
    }
  }

  Eigen::Isometry3d X_WTable = Eigen::Isometry3d::Identity();
  X_WTable.translation() = table.centre_W;
  scene.Add(Primitive::Box(0.5 * table.size, X_WTable, options.colours.table, "table"));
  if (options.table_legs) {
    const double leg_half = 0.015;
    const double bottom = table.centre_W.z() - 0.5 * table.size.z();
    for (int sx = -1; sx <= 1; sx += 2) {
      for (int sy = -1; sy <= 1; sy += 2) {
        Eigen::Isometry3d X_WLeg = Eigen::Isometry3d::Identity();
        X_WLeg.translation() = Eigen::Vector3d(
            table.centre_W.x() + sx * (0.5 * table.size.x() - 2 * leg_half),
            table.centre_W.y() + sy * (0.5 * table.size.y() - 2 * leg_half), 0.5 * bottom);
        scene.Add(Primitive::Box({leg_half, leg_half, 0.5 * bottom}, X_WLeg, options.colours.table,
                                 "table_leg"));
      }
    }
  }

  if (state.object != nullptr) {
    for (const sim::CollisionPrimitive& c : state.object->primitives) {
      scene.Add(FromCollision(c, state.X_WO * c.X_LG, options.colours.object, state.object->name));
    }
  }
  return scene;
}

Scene BuildRobotScene(const sim::RobotModel& model, const RobotState& state,
                      const RobotSceneOptions& options) {
  return BuildRobotScene(model, state, sim::Table(), options);
}

Eigen::Vector3d WorkspaceCentre(const sim::RobotModel& model) {
  const sim::PlacementRegion& region = sim::ObjectRegion();
  const Eigen::Vector3d region_centre(0.5 * (region.x_min + region.x_max),
                                      0.5 * (region.y_min + region.y_max),
                                      sim::Table().top_height_m);
  const int shoulder_joint = model.arm_joints()[0];
  const sim::Joint& joint = model.joints()[static_cast<std::size_t>(shoulder_joint)];
  const std::vector<Eigen::Isometry3d> X_WL =
      sim::LinkPoses(model, sim::ArmVector::Zero(), sim::FingerVector::Zero());
  const Eigen::Vector3d shoulder =
      (X_WL[static_cast<std::size_t>(joint.parent_link)] * joint.X_PJ).translation();
  return 0.5 * (region_centre + shoulder);
}

Camera WorkspaceCamera(const sim::RobotModel& model, std::string_view name) {
  return NamedCamera(name, WorkspaceCentre(model), kWorkspaceCameraDistance);
}

}  // namespace nicobench::render
