// Runs one trial of the dataset in a World: plan -> action script -> 60 Hz control loop
// (state machine, minimum-jerk Cartesian targets, IK, synergy targets, physics steps) ->
// logged rows; retries failed attempts with derived seeds.
//
// The control loop, per frame k (t = k / 60 s):
//   1. sense the World (palm pose, object pose, contacts) and run the state machine;
//      a finished script ends the trial (the finishing tick is not logged);
//   2. log the frame's 108 columns with the phase now active (frame 0 is preshape's first);
//   3. take the Cartesian palm target for t + 1/60 s, solve IK warm-started from the last
//      solution, and the synergy's 13 finger targets;
//   4. step the physics steps_per_frame times, the joint targets ramping linearly from
//      the previous frame's to the new ones (with the matching velocity feed-forward).
// Failures (each ends the attempt, counted by cause): the object leaves the hand while
// carrying, the IK misses the path (position error > ik_path_tolerance_m), a phase times
// out, the trial exceeds max_frames, or the physics faults. Before the loop every
// absolute waypoint of the script is checked with IK, so most unreachable plans fail
// before any step.
#pragma once

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "sim/control/action.h"
#include "sim/control/action_context.h"
#include "sim/control/ik_solver.h"
#include "sim/control/network_ik.h"
#include "sim/control/trial_plan.h"
#include "sim/generator/simulator_options.h"
#include "sim/logger/frame_logger.h"
#include "sim/model/robot_model.h"
#include "sim/world/world.h"

namespace nicobench::sim {

struct TrialRunnerOptions {
  WorldOptions world;
  SensorModelOptions sensor;  // what the log shows of the joints and the hand
  // The mechanism switches; the runner applies them to world.servo, sensor.enabled and
  // the IK method, which therefore need not be set here.
  SimulatorOptions simulator;
  int max_attempts = 40;  // per trial before the run is abandoned
  int max_frames = 900;   // 15 s: a hard bound on any attempt
  double ik_path_tolerance_m = 0.01;
  double ik_path_tolerance_rad = 0.35;
  double ik_orientation_weight = 0.3;
  // The network of the learned_ik mechanism. When null, the runner loads it from
  // ik_network_cache, training and writing it there first if it is missing or stale
  // (LoadOrTrainIkNetwork; relative paths from the working directory).
  std::shared_ptr<const IkNetwork> ik_network;
  std::filesystem::path ik_network_cache = "datasets/generated/ik_network.h5";
  // Refine the network's answer with SolveIk whenever it misses the tolerance of the
  // solve (planning: SolveIk's 0.2 mm / 2 mrad; path frames: the same, with 12
  // iterations), starting from the better of the network's answer and the warm start. Off = the raw network: a frame or waypoint it misses by
  // more than ik_path_tolerance_* is an unreachable target (retried, counted).
  bool ik_network_refine = true;
};

// Retry counts by cause (index = FailureCause; kNone unused).
using FailureCounts = std::array<std::int64_t, kFailureCauseCount>;

// Failed attempts by cause and by the phase they failed in: [cause][phase], with the
// extra last column kPlanningFailure for attempts refused before the first frame.
inline constexpr int kPlanningFailure = kPhaseCount;
using FailurePhaseCounts =
    std::array<std::array<std::int64_t, kPhaseCount + 1>, kFailureCauseCount>;

// One trial's logged data.
struct TrialResult {
  TrialPlan plan;                    // the successful attempt's plan
  std::vector<float> frames;         // length x kColumnCount, row-major
  std::vector<std::int32_t> phases;  // per frame
  FailureCounts failures{};          // failed attempts before the successful one, by cause
  FailurePhaseCounts failure_phases{};  // the same attempts by cause and phase
  // Object positions redrawn before an attempt because the IK pre-check found them out of
  // reach (reachable sampling; not attempts, no physics ran).
  std::int64_t pose_resamples = 0;
  std::int64_t length() const { return static_cast<std::int64_t>(phases.size()); }
};

// The outcome of one attempt (for tests and diagnostics).
struct AttemptOutcome {
  FailureCause failure = FailureCause::kNone;
  std::string reason;
  int failed_phase = kPlanningFailure;  // the phase the attempt failed in (a Phase index)
  std::vector<Phase> visited;           // phases entered, in order
};

class TrialRunner {
 public:
  // @param model  shared, must outlive the runner.
  TrialRunner(const RobotModel& model, const TrialRunnerOptions& options);
  ~TrialRunner();
  TrialRunner(const TrialRunner&) = delete;
  TrialRunner& operator=(const TrialRunner&) = delete;

  // Runs trial `trial` of the run `run_seed` until an attempt succeeds.
  // @throws InternalError when max_attempts attempts all fail (the message lists the
  //   causes): a systematic failure, never silently skipped.
  TrialResult Run(std::uint64_t run_seed, std::int64_t trial);

  // Runs one attempt of `plan`, filling `result->frames` / `phases` (cleared first).
  AttemptOutcome RunAttempt(const TrialPlan& plan, TrialResult* result);

  // Called after each logged frame of RunAttempt with the World as the controller sensed
  // it, the frame index and its phase (for diagnostics that need more than the log, such
  // as which hand part touches). Empty by default; it must not change the World.
  using FrameObserver = std::function<void(const World& world, int frame, Phase phase)>;
  void set_frame_observer(FrameObserver observer) { frame_observer_ = std::move(observer); }

  // Builds the attempt's script (grasp planning, synergy timing, reach variation) and
  // checks every absolute waypoint with IK, without physics. A failure is the attempt's
  // target_unreachable outcome.
  AttemptOutcome PrepareAttempt(const TrialPlan& plan, const Eigen::Isometry3d& X_WO,
                                const Eigen::Isometry3d& X_WT_home,
                                const Eigen::Vector3d& p_W_shoulder, ActionScript* script,
                                ReachVariation* variation) const;

  // Reachable sampling: redraws the plan's object position (from its own stream of the
  // trial seed, up to reachable_sampling.max_draws times) until PrepareAttempt succeeds. Returns the
  // number of redraws; the plan keeps its last draw if none passed.
  int SampleReachablePose(TrialPlan* plan) const;

  // The arm's home posture (frame 0 of every trial) and the hand's start synergy.
  const ArmVector& home_posture() const { return q_home_; }
  const TableRegion& region() const { return region_; }

  // Chooses the grasp of context->plan (palm tilt with reachable pre-grasp, grasp and
  // lift poses) and fills the context's grasp fields. False when none is reachable.
  bool PlanGrasp(ActionContext* context) const;
  // The rest of a grasp's plan once its pose X_grasp is reached at q_grasp: the pre-grasp
  // (solved with `approach`) and the lift (the spin free) reachable, within
  // pinch_clearance's rule for a precision grasp when that is on. Fills the context's grasp
  // poses when they hold.
  bool CompleteGrasp(ActionContext* context, const Eigen::Isometry3d& X_grasp,
                     const ArmVector& q_grasp, const IkOptions& approach) const;
  // The pinch_spin mechanism for PlanGrasp's tilt with grasp pose X_grasp_tilted, reached
  // at q_free with the spin free: the first of PinchSpinCandidates whose grasp and
  // pre-grasp the IK reaches with the spin held (and the lift with it free, as it runs),
  // within pinch_clearance's rule when that is on. Fills the context's grasp fields and
  // sets grasp_fixed_spin; false when no candidate is reachable.
  bool PlanGraspWithChosenSpin(ActionContext* context, const Eigen::Isometry3d& X_grasp_tilted,
                               const ArmVector& q_free) const;
  // The pinch_clearance rule: with the arm at q_grasp, the hand of context's precision
  // grasp, as it arrives and as it closes, stays above the table top.
  bool PinchClearsTable(const ActionContext& context, const ArmVector& q_grasp) const;
  World& world() { return *world_; }

 private:
  const RobotModel& model_;
  TrialRunnerOptions options_;
  std::unique_ptr<World> world_;
  std::unique_ptr<IkSolver> ik_;
  FrameLogger logger_;
  FrameObserver frame_observer_;
  Eigen::Vector3d ShoulderPosition(const World& world) const;

  ArmVector q_home_ = ArmVector::Zero();
  TableRegion region_;
  // The palm pose and shoulder position at the home posture (for the IK pre-check).
  Eigen::Isometry3d X_WT_home_ = Eigen::Isometry3d::Identity();
  Eigen::Vector3d p_W_shoulder_ = Eigen::Vector3d::Zero();
  int steps_per_frame_ = 4;
};

// The home posture of frame 0: the scenario's HomeConfiguration() (palm ~0.21 m over the
// table, facing left, clear of the object region).
ArmVector HomePosture(const RobotModel& model);

}  // namespace nicobench::sim
