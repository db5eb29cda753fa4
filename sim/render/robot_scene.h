// The renderer's view of a simulation state: every collision primitive of the robot at
// its forward-kinematics pose, the table and the object, coloured by group.
//
//   Scene scene = BuildRobotScene(DefaultRobotModel(), {q_arm, q_finger, &object, X_WO});
//   Image image = renderer.Render(scene, WorkspaceCamera(DefaultRobotModel(), "front"));
#pragma once

#include <Eigen/Geometry>
#include <string_view>

#include "sim/model/robot_model.h"
#include "sim/render/camera.h"
#include "sim/render/scene.h"
#include "sim/world/objects.h"

namespace nicobench::render {

// One state to draw: joint angles and the object's pose.
struct RobotState {
  sim::ArmVector q_arm = sim::ArmVector::Zero();           // rad, controller order
  sim::FingerVector q_finger = sim::FingerVector::Zero();  // rad, vocabulary order
  // The object (nullptr: none) and its pose X_WO (object frame O in the world W).
  const sim::ObjectSpec* object = nullptr;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
};

// Distinct colours per group (linear RGB in [0, 1]).
struct RobotSceneColours {
  Rgb body{0.78F, 0.78F, 0.76F};  // torso, head (ColourGroup::kBody)
  Rgb arm{0.22F, 0.42F, 0.78F};   // shoulder to wrist (kArm)
  Rgb hand{0.96F, 0.62F, 0.16F};  // palm and fingers (kHand)
  Rgb object{0.86F, 0.12F, 0.14F};
  Rgb table{0.58F, 0.45F, 0.32F};
};

struct RobotSceneOptions {
  RobotSceneColours colours;
  // Draw four legs under the table top (decoration only: the simulation's table is the
  // top box of TableSpec; legs make it recognisable as a table).
  bool table_legs = true;
};

// Builds the scene: the robot's primitives (tag = link name), the table (tag "table",
// legs "table_leg"), the object's primitives (tag = object name).
// @throws InputError if the state holds non-finite values.
Scene BuildRobotScene(const sim::RobotModel& model, const RobotState& state,
                      const sim::TableSpec& table, const RobotSceneOptions& options = {});
// Same, with the simulation's table (sim::Table()).
Scene BuildRobotScene(const sim::RobotModel& model, const RobotState& state,
                      const RobotSceneOptions& options = {});

// The point the named cameras look at: midway between the right shoulder (the
// r_shoulder_z joint at q = 0) and the centre of the object placement region on the
// table top (world frame, m).
Eigen::Vector3d WorkspaceCentre(const sim::RobotModel& model);
// Distance of the named cameras from WorkspaceCentre() [m]: frames robot and table.
inline constexpr double kWorkspaceCameraDistance = 1.3;

// NamedCamera(name, WorkspaceCentre(model), kWorkspaceCameraDistance).
// @throws InputError for an unknown name.
Camera WorkspaceCamera(const sim::RobotModel& model, std::string_view name);

}  // namespace nicobench::render
