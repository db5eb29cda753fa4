// What an action's script is built from, and the geometry the seven actions share.
//
// Every Make<Action>Action(context) returns the trial's ActionScript: the phase list with
// absolute arm goals computed from the object's pose, the palm's pose at frame 0 and the
// plan's variations (durations x tempo x per-phase factor, small waypoint offsets).
#pragma once

#include <Eigen/Geometry>

#include "sim/control/action.h"
#include "sim/control/pinch_posture.h"
#include "sim/control/trial_plan.h"
#include "sim/world/grasp.h"
#include "sim/world/objects.h"

namespace nicobench::sim {

struct ActionContext {
  TrialPlan plan;
  const ObjectSpec* object = nullptr;
  // The object's pose when the trial starts (resting on the table).
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  // The palm TCP pose at frame 0 (the home posture).
  Eigen::Isometry3d X_WT_home = Eigen::Isometry3d::Identity();
  // Height of the table top, z in W [m].
  double table_top_z = 0.0;
  // Shoulder position in W (the reach origin, for choosing approach directions).
  Eigen::Vector3d p_W_shoulder = Eigen::Vector3d::Zero();
  // Where the Eat action brings the object (in front of the mouth) [m].
  Eigen::Vector3d p_W_mouth = Eigen::Vector3d::Zero();
  // The grasp of pick, eat and place (set by the trial runner, reachable): palm TCP poses
  // before and at the grasp, the hand's pre-shape and its closed command.
  Eigen::Isometry3d X_WT_pregrasp = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_WT_grasp = Eigen::Isometry3d::Identity();
  Synergy grasp_preshape{};
  Synergy grasp_closed{};
  // The grasp's palm spin about its normal was chosen (pinch_spin, sim/world/grasp_spin.h):
  // the move to the grasp holds X_WT_grasp's whole orientation (ArmGoal::fixed_spin).
  bool grasp_fixed_spin = false;
  // The pinch_aim mechanism (SimulatorOptions): a precision grasp aims its pinch point,
  // from the hand's kinematics, for the spin the palm takes, and the fingers that take no
  // part in the pinch follow the index (pinch_posture.h). Off: the original centred palm
  // goal and curled fingers. Set from SimulatorOptions::pinch_aim (off by default).
  PinchAimOptions pinch_aim;
  // The power_aim mechanism (SimulatorOptions): the move to a power grasp aims the
  // object's site in the palm (GraspPointInPalm) for the spin the palm takes, as pinch_aim
  // does for the pinch point (ArmGoal::aim_point_T). Off: the palm goal of the planned spin.
  bool power_aim = false;
  // Its open_thumb part: the pre-shape's thumb in the palm plane for a wide object
  // (PowerPreshape); set by the trial runner, which plans the pre-shape.
  bool power_open_thumb = false;
};

// The grasp type of a Pick, Eat or Place grasp label (Power or Precision).
GraspType GraspTypeOf(GraspKind grasp);

// The closed grasp command of a Pick, Eat or Place grasp label (SynergyFor its hand
// configuration). For Precision with pinch_aim on, the other fingers follow the index
// (WithEnslavedFingers); off, they curl (55 deg).
Synergy GraspClosed(GraspKind grasp, const PinchAimOptions& pinch_aim);

// The open hand before a grasp: open for Power; for Precision the thumb already opposed,
// the index open, and the other fingers following the index with pinch_aim on (so
// extended), curled as in GraspClosed with it off.
Synergy GraspPreshape(GraspKind grasp, const PinchAimOptions& pinch_aim);

// The duration [s] of the phase at `position` in the action's sequence: base x tempo x
// the plan's factor for that position.
double PhaseDuration(const ActionContext& context, int position, double base_s);

// The rotation whose columns are the palm TCP axes: x along the fingers, z the palm normal
// (see sim/model/robot_model.h), y = z x x. `fingers` is orthogonalised against `normal`.
// @pre normal and fingers not parallel.
Eigen::Matrix3d PalmRotation(const Eigen::Vector3d& normal_W, const Eigen::Vector3d& fingers_W);

// Horizontal unit direction from the shoulder to the point, in W.
Eigen::Vector3d ReachDirection(const ActionContext& context, const Eigen::Vector3d& p_W);

// The palm pose of a grasp with the given tilt: the object's centre at GraspPointInPalm
// (for Precision, the pinch point; the move-to-grasp phase aims that point, see
// ArmGoal::aim_point_T).
Eigen::Isometry3d GraspPoseAtTilt(const ActionContext& context, double tilt_deg);
// The same for a given palm rotation R_WT (a tilt with a chosen spin).
Eigen::Isometry3d GraspPoseFor(const ActionContext& context, const Eigen::Matrix3d& R_WT);
// Where those poses put the object's centre in the palm TCP frame [m].
Eigen::Vector3d GraspSiteInPalm(const ActionContext& context);
// The pre-grasp: the grasp pose backed off kPregraspDistanceM along the palm normal.
inline constexpr double kPregraspDistanceM = 0.05;
Eigen::Isometry3d PregraspPose(const Eigen::Isometry3d& X_WT_grasp);

// The common preshape goal: the palm raised a little and turned towards the workspace.
Eigen::Isometry3d ReadyPose(const ActionContext& context);

// The preshape phase (position 0 of every action): the arm to ReadyPose, the hand to
// `hand` (open for the grasping actions, the dedicated configuration otherwise).
PhaseSpec PreshapePhase(const ActionContext& context, const Synergy& hand);

// The move-to-grasp and closing phases shared by pick, eat and place (positions 1, 2),
// appended to `script`.
void AppendReachAndGrasp(const ActionContext& context, ActionScript* script);

// A carrying phase's drop limit: object centre farther than this from the palm TCP.
double CarryDistance(const ActionContext& context);

// A pose with the given position and the rotation of another.
Eigen::Isometry3d PoseAt(const Eigen::Vector3d& p_W, const Eigen::Matrix3d& R_W);

// Gives the script's hand motions their channel windows for this trial (preshape: the
// reach's hand shaping; closing: the grasp's closure, stopping digits on contact).
// Leaves the script unchanged when options.enabled is false.
void ApplySynergyTiming(const SynergyTimingOptions& options, const TrialPlan& plan,
                        ActionScript* script);

// The script of the plan's action (dispatches to the seven Make...Action functions).
// @pre context.object != nullptr.
ActionScript MakeAction(const ActionContext& context);

}  // namespace nicobench::sim
