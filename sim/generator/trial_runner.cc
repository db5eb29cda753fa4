#include "sim/generator/trial_runner.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "core/common/check.h"
#include "sim/control/action_context.h"
#include "sim/control/hand_synergy.h"
#include "sim/control/ik.h"
#include "sim/model/kinematics.h"

namespace nicobench::sim {
namespace {

constexpr double kFrameRate = 60.0;
constexpr double kFramePeriod = 1.0 / kFrameRate;

IkOptions PathIkOptions(const TrialRunnerOptions& options) {
  IkOptions ik;
  ik.tcp = Tcp::kPalm;
  ik.orientation_weight = options.ik_orientation_weight;
  // Warm-started from the last frame's solution: a few iterations, no restarts.
  ik.max_iterations = 12;
  ik.restarts = 0;
  return ik;
}

IkOptions WaypointIkOptions(const TrialRunnerOptions& options) {
  IkOptions ik;
  ik.tcp = Tcp::kPalm;
  ik.orientation_weight = options.ik_orientation_weight;
  ik.max_iterations = 60;
  ik.restarts = 4;
  return ik;
}

bool WithinPathTolerance(const IkResult& ik, const TrialRunnerOptions& options) {
  return ik.position_error_m <= options.ik_path_tolerance_m &&
         ik.orientation_error_rad <= options.ik_path_tolerance_rad;
}

TableRegion RegionFromWorld() {
  const PlacementRegion& r = ObjectRegion();
  return TableRegion{r.x_min, r.x_max, r.y_min, r.y_max};
}

}  // namespace

Eigen::Vector3d MouthPosition() { return Eigen::Vector3d(0.16, -0.02, 0.80); }

ArmVector HomePosture(const RobotModel& model) {
  const PlacementRegion& r = ObjectRegion();
  const Eigen::Vector3d p_home(r.x_min - 0.04, 0.5 * (r.y_min + r.y_max) - 0.02,
                               Table().top_height_m + 0.14);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p_home;
  Eigen::Matrix3d R;
  // Palm down, fingers forward: x_T = +x_W, z_T = -z_W, y_T = z x x.
  R.col(0) = Eigen::Vector3d::UnitX();
  R.col(2) = -Eigen::Vector3d::UnitZ();
  R.col(1) = R.col(2).cross(R.col(0));
  X.linear() = R;
  IkOptions ik;
  ik.tcp = Tcp::kPalm;
  ik.orientation_weight = 0.3;
  ik.max_iterations = 200;
  ik.restarts = 12;
  const ArmVector q_mid = 0.5 * (model.arm_lower() + model.arm_upper());
  IkResult result = SolveIk(model, X, q_mid, ik);
  if (!result.converged) {
    // Position first: any orientation the arm can reach there.
    ik.orientation_weight = 0.0;
    result = SolveIk(model, X, q_mid, ik);
  }
  NB_DEMAND(result.converged);
  return result.q;
}

TrialRunner::TrialRunner(const RobotModel& model, const TrialRunnerOptions& options)
    : model_(model),
      options_(options),
      world_(std::make_unique<World>(model, options.world)),
      q_home_(HomePosture(model)),
      region_(RegionFromWorld()) {
  const double steps = kFramePeriod / world_->step_size();
  steps_per_frame_ = static_cast<int>(std::lround(steps));
  NB_DEMAND(steps_per_frame_ >= 1 && std::abs(steps - steps_per_frame_) < 1e-9);
}

TrialRunner::~TrialRunner() = default;

AttemptOutcome TrialRunner::RunAttempt(const TrialPlan& plan, TrialResult* result) {
  result->frames.clear();
  result->phases.clear();
  AttemptOutcome outcome;
  const ObjectSpec& object = AllObjects().at(static_cast<std::size_t>(plan.object));
  World& world = *world_;

  // The scene: home posture, hand open, the object resting at its planned pose.
  const Synergy hand_open = SynergyFor(HandConfiguration::kOpen);
  const FingerVector q_open = FingerTargets(hand_open);
  world.Reset(q_home_, q_open);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() =
      Eigen::Vector3d(plan.object_x, plan.object_y, Table().top_height_m + object.rest_height_m);
  X_WO.linear() = Eigen::AngleAxisd(plan.object_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  world.PlaceObject(object, X_WO);
  World::SeedOdeRandom(plan.ode_seed);

  ActionContext context;
  context.plan = plan;
  context.object = &object;
  context.X_WO = X_WO;
  context.X_WT_home = world.TcpPose(Tcp::kPalm);
  context.table_top_z = Table().top_height_m;
  const int shoulder = model_.joints()[model_.arm_joints()[0]].child_link;
  context.p_W_shoulder = world.LinkPose(shoulder).translation();
  context.p_W_mouth = MouthPosition();
  ActionScript script = MakeAction(context);

  // Every absolute waypoint must be reachable (chained warm starts, as executed).
  {
    ArmVector q = q_home_;
    const IkOptions ik = WaypointIkOptions(options_);
    for (const PhaseSpec& spec : script.phases) {
      if (spec.arm.mode != ArmGoal::Mode::kAbsolute) continue;
      const IkResult r = SolveIk(model_, spec.arm.pose, q, ik);
      if (!WithinPathTolerance(r, options_)) {
        outcome.failure = FailureCause::kTargetUnreachable;
        std::ostringstream reason;
        reason << PhaseName(spec.label) << ": waypoint unreachable (position error "
               << r.position_error_m << " m, orientation error " << r.orientation_error_rad
               << " rad)";
        outcome.reason = reason.str();
        return outcome;
      }
      q = r.q;
    }
  }

  ActionRunner runner(std::move(script), context.X_WT_home, hand_open);
  logger_.BeginTrial();
  const IkOptions ik_options = PathIkOptions(options_);
  ArmVector q_target = q_home_;
  FingerVector finger_target = q_open;
  std::vector<float> row(kColumnCount);
  const int action = static_cast<int>(plan.action);
  const int grasp = static_cast<int>(plan.grasp);

  for (int frame = 0;; ++frame) {
    const double t = frame * kFramePeriod;
    SensedState sensed;
    sensed.time = t;
    sensed.X_WT = world.TcpPose(Tcp::kPalm);
    sensed.p_WO = world.ObjectPose().translation();
    const HandContacts& contacts = world.HandObjectContacts();
    sensed.object_contact = contacts.any();
    sensed.grasp_contact =
        contacts.touches(HandPart::kThumb) &&
        (contacts.touches(HandPart::kIndex) || contacts.touches(HandPart::kMiddle) ||
         contacts.touches(HandPart::kPinky));
    runner.Update(sensed);
    if (runner.failure() != FailureCause::kNone) {
      outcome.failure = runner.failure();
      outcome.reason = runner.failure_reason();
      break;
    }
    if (runner.finished()) break;
    if (frame >= options_.max_frames) {
      outcome.failure = FailureCause::kTimeout;
      outcome.reason = "trial longer than max_frames";
      break;
    }

    FrameLabels labels;
    labels.trial = plan.trial;
    labels.frame = frame;
    labels.time = t;
    labels.action = action;
    labels.grasp = grasp;
    labels.phase = static_cast<int>(runner.phase());
    logger_.Log(world, labels, row);
    result->frames.insert(result->frames.end(), row.begin(), row.end());
    result->phases.push_back(labels.phase);

    // The next frame's targets.
    const ControlCommand command = runner.CommandAt(t + kFramePeriod);
    const IkResult ik = SolveIk(model_, command.X_WT, q_target, ik_options);
    if (!WithinPathTolerance(ik, options_)) {
      outcome.failure = FailureCause::kTargetUnreachable;
      std::ostringstream reason;
      reason << PhaseName(runner.phase()) << ": path point unreachable at frame " << frame
             << " (position error " << ik.position_error_m << " m)";
      outcome.reason = reason.str();
      break;
    }
    const FingerVector finger_next = FingerTargets(ClampSynergy(command.hand));
    const ArmVector dq_ff = (ik.q - q_target) * kFrameRate;
    for (int s = 1; s <= steps_per_frame_; ++s) {
      const double w = static_cast<double>(s) / steps_per_frame_;
      world.SetArmTargets(q_target + w * (ik.q - q_target), dq_ff);
      world.SetFingerTargets(finger_target + w * (finger_next - finger_target));
      world.Step();
    }
    q_target = ik.q;
    finger_target = finger_next;
    if (world.faulted()) {
      outcome.failure = FailureCause::kPhysicsFault;
      outcome.reason = world.fault().reason;
      break;
    }
  }
  outcome.visited = runner.visited();
  return outcome;
}

TrialResult TrialRunner::Run(std::uint64_t run_seed, std::int64_t trial) {
  TrialResult result;
  std::ostringstream causes;
  for (int attempt = 0; attempt < options_.max_attempts; ++attempt) {
    const TrialPlan plan = PlanTrial(run_seed, trial, attempt, AllObjects(), region_);
    const AttemptOutcome outcome = RunAttempt(plan, &result);
    if (outcome.failure == FailureCause::kNone) {
      result.plan = plan;
      return result;
    }
    ++result.failures[static_cast<int>(outcome.failure)];
    causes << "\n  attempt " << attempt << ": " << FailureCauseName(outcome.failure) << ": "
           << outcome.reason;
  }
  std::ostringstream message;
  message << "trial " << trial << " ("
          << ActionName(PlanTrial(run_seed, trial, 0, AllObjects(), region_).action) << ") failed "
          << options_.max_attempts << " attempts:" << causes.str();
  throw InternalError(message.str());
}

}  // namespace nicobench::sim
