// The action/phase framework: an action is a state machine of phases, each with an arm
// trajectory target, a hand target, an exit condition the robot can sense and a timeout.
//
// The seven actions and their phase sequences (labels are 0-based indices, the vocabulary
// of datasets/labels.h and datasets/FORMAT.md):
//
//   action (index)  phases
//   pick  (0)       preshape, move-to-grasp, closing, lift, pick-hold, pick-return
//   eat   (1)       preshape, move-to-grasp, closing, move-to-eat, eat-hold, open-after-eat
//   place (2)       preshape, move-to-grasp, closing, lift, transport, lower, release,
//                   place-retract
//   push  (3)       preshape, move-to-push, push-contact, push, push-retract
//   tap   (4)       preshape, move-to-tap, tap-down, tap-up, tap-retract
//   point (5)       preshape, move-to-point, point-hold, point-retract
//   wave  (6)       preshape, raise-arm, wave, lower-arm
//
// Phases that are the same motion share one label: every action starts with preshape;
// pick, eat and place share move-to-grasp and closing; pick and place share lift.
// 27 labels in all:
//    0 preshape        1 move-to-grasp    2 closing         3 lift
//    4 pick-hold       5 pick-return      6 move-to-eat     7 eat-hold
//    8 open-after-eat  9 transport       10 lower          11 release
//   12 place-retract  13 move-to-push    14 push-contact   15 push
//   16 push-retract   17 move-to-tap     18 tap-down       19 tap-up
//   20 tap-retract    21 move-to-point   22 point-hold     23 point-retract
//   24 raise-arm      25 wave            26 lower-arm
//
// Execution model. An ActionScript is plain data (a list of PhaseSpec) built per trial by
// the action's Make...Action function from the trial's plan. An ActionRunner executes it
// at the 60 Hz control rate: each tick it takes the SensedState, decides whether the
// current phase's exit condition holds (then enters the next phase) or its timeout
// expired (then the trial fails), and returns the Cartesian target of the palm TCP and
// the hand synergy command for the next tick. The arm target of a phase is a minimum-jerk
// segment from the command at the phase's entry (continuous commands across phases) to
// the phase's goal; the hand target is a minimum-jerk blend between synergy vectors.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/label_counts.h"
#include "sim/control/hand_synergy.h"
#include "sim/control/min_jerk.h"
#include "sim/control/synergy_timing.h"

namespace nicobench::sim {

// The 27 phase labels, in vocabulary order.
// Names and sequences agree with datasets/labels.h (a test checks it).
enum class Phase : int {
  kPreshape = 0,
  kMoveToGrasp,
  kClosing,
  kLift,
  kPickHold,
  kPickReturn,
  kMoveToEat,
  kEatHold,
  kOpenAfterEat,
  kTransport,
  kLower,
  kRelease,
  kPlaceRetract,
  kMoveToPush,
  kPushContact,
  kPush,
  kPushRetract,
  kMoveToTap,
  kTapDown,
  kTapUp,
  kTapRetract,
  kMoveToPoint,
  kPointHold,
  kPointRetract,
  kRaiseArm,
  kWave,
  kLowerArm,
};
static_assert(static_cast<int>(Phase::kLowerArm) + 1 == kPhaseCount);

// The 7 actions, in vocabulary order.
enum class ActionKind : int { kPick = 0, kEat, kPlace, kPush, kTap, kPoint, kWave };
static_assert(static_cast<int>(ActionKind::kWave) + 1 == kActionCount);

// Grasp labels (vocabulary order): pick/eat/place use kPower or kPrecision, the other
// actions their own dedicated hand configuration.
enum class GraspKind : int { kPower = 0, kPrecision, kPush, kTap, kPoint, kWave };
static_assert(static_cast<int>(GraspKind::kWave) + 1 == kGraspCount);

std::string_view PhaseName(Phase phase);
std::string_view ActionName(ActionKind action);
std::string_view GraspName(GraspKind grasp);
// Each action's phase sequence, as in the table above.
const std::vector<Phase>& PhaseSequence(ActionKind action);
// The hand configuration a grasp label stands for.
HandConfiguration HandConfigurationFor(GraspKind grasp);

// Why a trial failed; counted per cause by the generator, which retries the trial.
enum class FailureCause : int {
  kNone = 0,
  kObjectDropped,      // the object left the hand during a carrying phase
  kTargetUnreachable,  // the IK found no joint solution for a waypoint or path point
  kTimeout,            // a phase's exit condition did not come true in time
  kPhysicsFault,       // NaN, blow-up or a joint far outside its limits
};
inline constexpr int kFailureCauseCount = 5;
std::string_view FailureCauseName(FailureCause cause);

// What the robot can sense at one control tick (all in the world frame W).
struct SensedState {
  double time = 0.0;                                       // s since the trial's frame 0
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  // measured palm TCP pose
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();          // object centre [m]
  bool object_contact = false;                             // any hand link touches the object
  bool grasp_contact = false;  // HandContacts::grasp(), or pinch() for a precision grasp
  // Per synergy channel (SynergyChannel order): its digit touches the object (the thumb
  // for both thumb channels, the middle or pinky finger for finger closure).
  std::array<bool, kSynergyChannelCount> channel_contact{};
};

// When a phase ends (besides its minimum time and the hold that follows).
enum class ExitCondition {
  // Arm and hand trajectories complete and the measured TCP within the position tolerance
  // of the phase's arm goal; then `hold` more seconds.
  kMotionDone,
  // Grasp contact (thumb + opposing finger) present continuously for `hold` seconds
  // after the hand closed at least halfway.
  kGraspClosed,
  // Any hand-object contact made; the phase ends `hold` seconds later.
  kContact,
  // Hand motion done and the grasp released (no longer thumb and an opposing finger on
  // the object) for `hold` seconds.
  kReleased,
};

// The arm part of a phase: where the palm TCP goes.
struct ArmGoal {
  enum class Mode {
    kHold,      // keep the entry command
    kAbsolute,  // go to `pose` (X_WT target in W)
    kRelative,  // translate by pose.translation() (in W), rotation unchanged
  };
  Mode mode = Mode::kHold;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  double duration = 0.0;  // s, of the minimum-jerk segment
  // Height [m] of an upward arc added to the straight path (4 s (1 - s) arc_height along
  // +z_W, zero at both ends): approaches from above without sweeping through the object.
  double arc_height_m = 0.0;
  // An optional via pose (kAbsolute only): the first `via_fraction` of the duration goes
  // to `via` (e.g. the pre-grasp pose), the rest from there to `pose`, each a
  // minimum-jerk segment.
  bool has_via = false;
  Eigen::Isometry3d via = Eigen::Isometry3d::Identity();
  double via_fraction = 0.6;
  // A sideways bow of the path (reach variability): lateral_bow_ratio x the chord length,
  // perpendicular to the chord in the horizontal plane (z_W x chord; negative bows the
  // other way), with the arc's 4 s (1 - s) shape over the whole duration.
  double lateral_bow_ratio = 0.0;
  // An oscillation superposed on the goal (the wave): translation amplitude [m] along
  // `oscillation_axis` (unit, W) and rotation amplitude [rad] about the same axis,
  // `cycles` full cycles spread over `duration`, with smooth onset and end.
  Eigen::Vector3d oscillation_axis = Eigen::Vector3d::UnitY();
  double oscillation_amplitude_m = 0.0;
  double oscillation_amplitude_rad = 0.0;
  int oscillation_cycles = 0;
  // A point of the palm TCP frame [m] that the goal aims (kAbsolute): `pose` puts it at
  // pose * aim_point_T. The IK leaves the palm's spin about its normal free, so the spin
  // the arm takes differs from pose's; the runner turns the point with the measured spin
  // and moves the goal so the point stays on target (blended in over the phase by its
  // minimum-jerk progress). Zero aims the TCP itself, which no spin moves.
  Eigen::Vector3d aim_point_T = Eigen::Vector3d::Zero();
  // The IK holds the palm's whole orientation, its spin about the normal included
  // (kAbsolute; a precision grasp's chosen spin, sim/world/grasp_spin.h), from the via
  // point on (the whole phase without one): the transport to the via leaves the spin free,
  // and the segment from there turns the palm from its measured spin to the goal's, so
  // the hand turns smoothly. False: the spin is left to the IK.
  bool fixed_spin = false;
};

// The hand part of a phase: a minimum-jerk blend from the entry synergy to `target`.
struct HandGoal {
  bool keep = true;  // keep the entry synergy
  Synergy target{};
  double duration = 0.0;  // s
  // Each channel's window within `duration` (synchronous: one shared profile).
  ChannelTiming timing = SynchronousTiming();
  // Closing onto an object: a channel stops when its digit touches the object, at its
  // value then plus `contact_squeeze_deg` towards the target (never past it).
  bool stop_on_contact = false;
  double contact_squeeze_deg = 0.0;
};

struct PhaseSpec {
  Phase label = Phase::kPreshape;
  ArmGoal arm;
  HandGoal hand;
  ExitCondition exit = ExitCondition::kMotionDone;
  double hold = 0.0;     // s, see ExitCondition
  double timeout = 5.0;  // s in this phase before the trial fails with kTimeout
  // Carrying phases: the object must stay within `carry_distance_m` of the palm TCP.
  bool carrying = false;
  double carry_distance_m = 0.0;
  // The measured TCP must be within this of the arm goal for kMotionDone.
  double position_tolerance_m = 0.045;
};

struct ActionScript {
  ActionKind action = ActionKind::kPick;
  GraspKind grasp = GraspKind::kPower;
  std::vector<PhaseSpec> phases;
};

// The command for one control tick.
struct ControlCommand {
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  // palm TCP target
  Synergy hand{};
};

// R_goal turned about its normal so that its x axis is R_actual's projected on the palm
// plane: R_goal's normal with R_actual's spin (R_goal when R_actual's x axis lies along
// the normal).
Eigen::Matrix3d WithSpinOf(const Eigen::Matrix3d& R_goal, const Eigen::Matrix3d& R_actual);

// The shift of a palm goal R_goal that keeps the palm point p_T where R_goal puts it
// when the palm takes the spin about R_goal's normal that R_actual has:
// (R_goal - WithSpinOf(R_goal, R_actual)) p_T. Zero when the spins agree.
Eigen::Vector3d SpinCorrection(const Eigen::Matrix3d& R_goal, const Eigen::Matrix3d& R_actual,
                               const Eigen::Vector3d& p_T);

// Executes an ActionScript. One per trial; not thread-safe (one per worker).
class ActionRunner {
 public:
  // @param X_WT_initial  the palm TCP pose at frame 0 (the measured rest pose).
  // @param hand_initial  the synergy the hand holds at frame 0.
  // @pre script.phases is not empty.
  ActionRunner(ActionScript script, const Eigen::Isometry3d& X_WT_initial,
               const Synergy& hand_initial);

  // Runs the state machine at the tick of `state.time`: leaves the current phase when its
  // exit condition holds (possibly several in one tick only if they end at once; at most
  // one transition per tick here), or fails it on timeout / drop. Call once per frame
  // with increasing times.
  void Update(const SensedState& state);

  // The command for time t (normally the next tick), from the current phase's
  // trajectories. @pre !finished() || t >= last update time.
  ControlCommand CommandAt(double t) const;

  // The phase active at the last Update (the frame's label).
  Phase phase() const { return script_.phases[index_].label; }
  int phase_index() const { return index_; }
  // True once the final phase's exit condition held (the trial succeeded).
  bool finished() const { return finished_; }
  FailureCause failure() const { return failure_; }
  // A human-readable reason for the failure ("closing: no grasp contact within 2.0 s").
  const std::string& failure_reason() const { return failure_reason_; }
  // Phases entered so far, in order (for tests).
  const std::vector<Phase>& visited() const { return visited_; }
  const ActionScript& script() const { return script_; }

  // The arm goal of the current phase, with its oscillation excluded.
  const Eigen::Isometry3d& arm_goal() const { return segment_.end(); }
  // True while the IK must hold the command's whole orientation (ArmGoal::fixed_spin).
  bool holding_spin() const { return holding_spin_; }

 private:
  // Enters phase `index` at `time`, starting its trajectories from the given command.
  void Enter(int index, double time, const ControlCommand& from);
  bool ExitHolds(const SensedState& state, double phase_time);
  // Restarts the segment to the goal from X_start's position with the palm's measured
  // spin, over `duration`, and holds the spin from now on.
  void HoldSpinFrom(const Eigen::Isometry3d& X_start, double duration);

  ActionScript script_;
  int index_ = 0;
  double phase_start_ = 0.0;
  double condition_since_ = -1.0;  // time the exit condition first held, -1 if not
  bool finished_ = false;
  FailureCause failure_ = FailureCause::kNone;
  std::string failure_reason_;
  std::vector<Phase> visited_;
  MinJerkPose segment_;
  MinJerkPose via_segment_;  // used while t < via_time_ when the phase has a via pose
  double via_time_ = 0.0;
  Synergy hand_start_{};
  Synergy hand_end_{};
  double hand_duration_ = 0.0;
  ChannelTiming hand_timing_ = SynchronousTiming();
  bool hand_synchronous_ = true;
  // Channels stopped on contact in this phase, and the values they hold.
  std::array<bool, kSynergyChannelCount> frozen_{};
  Synergy frozen_value_{};
  Eigen::Vector3d bow_offset_ = Eigen::Vector3d::Zero();  // peak lateral displacement [m]
  // The palm rotation of the last Update (for ArmGoal::aim_point_T).
  Eigen::Matrix3d R_WT_sensed_ = Eigen::Matrix3d::Identity();
  bool holding_spin_ = false;
};

}  // namespace nicobench::sim
