#include "sim/generator/trial_runner.h"

#include <Eigen/SVD>
#include <cmath>
#include <numbers>
#include <sstream>

#include "core/common/check.h"
#include "sim/control/action_context.h"
#include "sim/control/hand_synergy.h"
#include "sim/control/ik.h"
#include "sim/control/min_jerk.h"
#include "sim/generator/generator.h"
#include "sim/model/kinematics.h"
#include "sim/world/grasp_spin.h"
#include "sim/world/hand_clearance.h"
#include "sim/world/scenario.h"

namespace nicobench::sim {
namespace {

constexpr double kFrameRate = 60.0;
constexpr double kFramePeriod = 1.0 / kFrameRate;
// Salt of the reachable-sampling position draws.
constexpr std::uint64_t kReachablePoseSalt = 0x9e5a3b;

IkOptions PathIkOptions(const TrialRunnerOptions& options) {
  IkOptions ik;
  ik.tcp = Tcp::kPalm;
  ik.orientation_weight = options.ik_orientation_weight;
  ik.free_rotation_about_z = true;
  // Warm-started from the last frame's solution: a few iterations, no restarts.
  ik.max_iterations = 12;
  ik.restarts = 0;
  return ik;
}

IkOptions WaypointIkOptions(const TrialRunnerOptions& options) {
  IkOptions ik;
  ik.tcp = Tcp::kPalm;
  ik.orientation_weight = options.ik_orientation_weight;
  ik.free_rotation_about_z = true;
  ik.max_iterations = 60;
  ik.restarts = 4;
  return ik;
}

// The same solve with the palm's spin about its normal held (ArmGoal::fixed_spin).
IkOptions HoldingSpin(IkOptions ik) {
  ik.free_rotation_about_z = false;
  return ik;
}

bool WithinPathTolerance(const IkResult& ik, const TrialRunnerOptions& options) {
  return ik.position_error_m <= options.ik_path_tolerance_m &&
         ik.orientation_error_rad <= options.ik_path_tolerance_rad;
}

// Salt of the sensor model's noise stream, derived from the attempt's key.
constexpr std::uint64_t kSensorSalt = 0x53454e53;  // "SENS"

// The unit joint direction that moves neither the palm's position nor its normal: the
// elbow's swivel about the shoulder-wrist line. Its sign makes r_shoulder_y (joint 1)
// increase, so a per-trial offset moves every trial's elbow the same way.
ArmVector PalmTaskNullSpace(const RobotModel& model, const ArmVector& q) {
  Eigen::Isometry3d X;
  TcpJacobian J = ComputeTcpJacobian(model, q, FingerVector::Zero(), Tcp::kPalm, &X);
  const Eigen::Vector3d z = X.linear().col(2);
  J.bottomRows<3>() = (Eigen::Matrix3d::Identity() - z * z.transpose()) * J.bottomRows<3>();
  const Eigen::JacobiSVD<Eigen::Matrix<double, 6, 6>> svd(J, Eigen::ComputeFullV);
  ArmVector n = svd.matrixV().col(5);
  if (n[1] < 0.0) n = -n;
  return n;
}

Eigen::Isometry3d ObjectPose(const TrialPlan& plan, const ObjectSpec& object) {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() =
      Eigen::Vector3d(plan.object_x, plan.object_y, Table().top_height_m + object.rest_height_m);
  X_WO.linear() = Eigen::AngleAxisd(plan.object_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return X_WO;
}

// A grasp pose is usable when the solve converged; the raw network never meets
// SolveIk's 0.2 mm tolerance, so for it the path tolerance is the test.
bool GraspReachable(const IkResult& ik, const TrialRunnerOptions& options) {
  const bool raw_network = IkMethodOf(options.simulator) == IkMethod::kNetwork && !options.ik_network_refine;
  return ik.converged || (raw_network && WithinPathTolerance(ik, options));
}

// The options with the mechanism switches applied to the components they turn on or off.
TrialRunnerOptions WithSwitchesApplied(TrialRunnerOptions options) {
  options.world.servo = options.simulator.servo.enabled;
  options.sensor.enabled = options.simulator.sensor.enabled;
  return options;
}

std::unique_ptr<IkSolver> MakeIkSolver(const RobotModel& model, const TrialRunnerOptions& options) {
  if (IkMethodOf(options.simulator) == IkMethod::kDls) return std::make_unique<DlsIkSolver>(model);
  std::shared_ptr<const IkNetwork> network = options.ik_network;
  if (network == nullptr) {
    TrialRunnerOptions attached = options;
    AttachIkNetwork(model, &attached, options.ik_network_cache, Parallelism(1));
    network = attached.ik_network;
  }
  return std::make_unique<NetworkIkSolver>(model, *network,
                                           NetworkIkOptions{.refine = options.ik_network_refine});
}

}  // namespace

ArmVector HomePosture(const RobotModel& model) {
  const ArmVector q = HomeConfiguration();
  NB_DEMAND((q.array() >= model.arm_lower().array()).all() &&
            (q.array() <= model.arm_upper().array()).all());
  return q;
}

TrialRunner::TrialRunner(const RobotModel& model, const TrialRunnerOptions& options)
    : model_(model),
      options_(WithSwitchesApplied(options)),
      world_(std::make_unique<World>(model, options_.world)),
      ik_(MakeIkSolver(model, options_)),
      logger_(options_.sensor),
      q_home_(HomePosture(model)),
      region_(ObjectRegion()) {
  const double steps = kFramePeriod / world_->step_size();
  steps_per_frame_ = static_cast<int>(std::lround(steps));
  NB_DEMAND(steps_per_frame_ >= 1 && std::abs(steps - steps_per_frame_) < 1e-9);
  world_->Reset(q_home_, FingerTargets(SynergyFor(HandConfiguration::kOpen)));
  X_WT_home_ = world_->TcpPose(Tcp::kPalm);
  p_W_shoulder_ = ShoulderPosition(*world_);
}

Eigen::Vector3d TrialRunner::ShoulderPosition(const World& world) const {
  const int shoulder = model_.joints()[model_.arm_joints()[0]].child_link;
  return world.LinkPose(shoulder).translation();
}

int TrialRunner::SampleReachablePose(TrialPlan* plan) const {
  const ObjectSpec& object = AllObjects().at(static_cast<std::size_t>(plan->object));
  const auto stream = static_cast<std::uint64_t>(plan->trial);
  // Its own stream: the plan's other draws stay as they were.
  Rng rng(Rng(plan->trial_seed, stream).DeriveSeed(kReachablePoseSalt), stream);
  ActionScript script;
  ReachVariation variation;
  for (int draw = 0; draw < options_.simulator.reachable_sampling.max_draws; ++draw) {
    if (draw > 0) {
      plan->object_x = rng.Uniform(region_.x_min, region_.x_max);
      plan->object_y = rng.Uniform(region_.y_min, region_.y_max);
    }
    const AttemptOutcome outcome = PrepareAttempt(*plan, ObjectPose(*plan, object), X_WT_home_,
                                                  p_W_shoulder_, &script, &variation);
    if (outcome.failure == FailureCause::kNone) return draw;
  }
  return options_.simulator.reachable_sampling.max_draws - 1;
}

TrialRunner::~TrialRunner() = default;

bool TrialRunner::PinchClearsTable(const ActionContext& context, const ArmVector& q_grasp) const {
  // The hand as it arrives (the pre-shape, its thumb still abducted under synergy timing)
  // and as it closes.
  Synergy arriving = context.grasp_preshape;
  if (options_.simulator.synergy_timing.enabled) {
    arriving.thumb_rotation = SynergyFor(HandConfiguration::kOpen).thumb_rotation;
  }
  for (const Synergy& hand : {arriving, context.grasp_closed}) {
    if (HandHeightAbovePlane(model_, q_grasp, FingerTargets(hand), context.table_top_z) < 0.0) {
      return false;
    }
  }
  return true;
}

bool TrialRunner::PlanGrasp(ActionContext* context) const {
  // Tilts tried in order (the first reachable wins): a grasp from the right and above.
  constexpr std::array<double, 5> kTilts = {60.0, 45.0, 75.0, 30.0, 90.0};
  IkOptions ik = WaypointIkOptions(options_);
  context->grasp_preshape = GraspPreshape(context->plan.grasp, context->pinch_aim);
  if (context->plan.grasp == GraspKind::kPower && context->power_aim && context->power_open_thumb) {
    context->grasp_preshape = PowerPreshape(model_, *context->object);
  }
  context->grasp_closed = GraspClosed(context->plan.grasp, context->pinch_aim);
  const bool choose_spin = context->plan.grasp == GraspKind::kPrecision &&
                           options_.simulator.pinch_spin.enabled &&
                           HorizontalLongAxis(*context->object).has_value();
  for (double tilt : kTilts) {
    const Eigen::Isometry3d X_grasp = GraspPoseAtTilt(*context, tilt);
    const IkResult grasp = ik_->Solve(X_grasp, q_home_, ik);
    if (!GraspReachable(grasp, options_)) continue;
    if (choose_spin) {
      if (PlanGraspWithChosenSpin(context, X_grasp, grasp.q)) return true;
      continue;
    }
    if (CompleteGrasp(context, X_grasp, grasp.q, ik)) return true;
  }
  return false;
}

bool TrialRunner::CompleteGrasp(ActionContext* context, const Eigen::Isometry3d& X_grasp,
                                const ArmVector& q_grasp, const IkOptions& approach) const {
  const Eigen::Isometry3d X_pre = PregraspPose(X_grasp);
  Eigen::Isometry3d X_lift = X_grasp;
  X_lift.translation().z() += 0.10;
  const IkResult pre = ik_->Solve(X_pre, q_grasp, approach);
  const IkResult lift = ik_->Solve(X_lift, q_grasp, WaypointIkOptions(options_));
  if (!GraspReachable(pre, options_) || !GraspReachable(lift, options_)) return false;
  if (context->plan.grasp == GraspKind::kPrecision && options_.simulator.pinch_clearance.enabled &&
      !PinchClearsTable(*context, q_grasp)) {
    return false;
  }
  context->X_WT_grasp = X_grasp;
  context->X_WT_pregrasp = X_pre;
  return true;
}

bool TrialRunner::PlanGraspWithChosenSpin(ActionContext* context,
                                          const Eigen::Isometry3d& X_grasp_tilted,
                                          const ArmVector& q_free) const {
  IkOptions held = HoldingSpin(WaypointIkOptions(options_));
  // Warm-started from the free solution a few degrees of spin away: no restarts.
  held.restarts = 0;
  const Eigen::Matrix3d R_free = WithSpinOf(
      X_grasp_tilted.linear(), TcpPose(model_, q_free, FingerVector::Zero(), Tcp::kPalm).linear());
  const std::vector<Eigen::Matrix3d> spins = PinchSpinCandidates(
      model_, FingerTargets(context->grasp_preshape), *context->object, context->X_WO.linear(),
      GraspSiteInPalm(*context), R_free, kPregraspDistanceM);
  for (const Eigen::Matrix3d& R : spins) {
    const Eigen::Isometry3d X_grasp = GraspPoseFor(*context, R);
    const IkResult grasp = ik_->Solve(X_grasp, q_free, held);
    if (!GraspReachable(grasp, options_)) continue;
    // The approach holds the spin; the lift leaves it free, as it runs.
    if (CompleteGrasp(context, X_grasp, grasp.q, held)) {
      context->grasp_fixed_spin = true;
      return true;
    }
  }
  return false;
}

AttemptOutcome TrialRunner::PrepareAttempt(const TrialPlan& plan, const Eigen::Isometry3d& X_WO,
                                           const Eigen::Isometry3d& X_WT_home,
                                           const Eigen::Vector3d& p_W_shoulder,
                                           ActionScript* script,
                                           ReachVariation* variation) const {
  AttemptOutcome outcome;
  const ObjectSpec& object = AllObjects().at(static_cast<std::size_t>(plan.object));
  ActionContext context;
  context.plan = plan;
  context.object = &object;
  context.X_WO = X_WO;
  context.X_WT_home = X_WT_home;
  context.table_top_z = Table().top_height_m;
  context.p_W_shoulder = p_W_shoulder;
  context.p_W_mouth = MouthPosition();
  context.pinch_aim = options_.simulator.pinch_aim;
  context.power_aim = options_.simulator.power_aim.enabled;
  context.power_open_thumb = options_.simulator.power_aim.open_thumb;
  if (plan.action == ActionKind::kPick || plan.action == ActionKind::kEat ||
      plan.action == ActionKind::kPlace) {
    if (!PlanGrasp(&context)) {
      outcome.failure = FailureCause::kTargetUnreachable;
      outcome.reason = "move-to-grasp: no reachable grasp at any palm tilt";
      return outcome;
    }
  }
  *script = MakeAction(context);
  ApplySynergyTiming(options_.simulator.synergy_timing, plan, script);
  *variation = DrawReachVariation(options_.simulator.reach_variability, plan.trial_seed, plan.trial);
  if (options_.simulator.reach_variability.enabled) ApplyReachVariation(*variation, script);

  // Every absolute waypoint must be reachable (chained warm starts, as executed).
  {
    ArmVector q = q_home_;
    const IkOptions free = WaypointIkOptions(options_);
    const IkOptions held = HoldingSpin(free);
    for (const PhaseSpec& spec : script->phases) {
      if (spec.arm.mode != ArmGoal::Mode::kAbsolute) continue;
      const IkOptions& ik = spec.arm.fixed_spin ? held : free;
      if (spec.arm.has_via) {
        const IkResult via = ik_->Solve(spec.arm.via, q, free);
        if (WithinPathTolerance(via, options_)) q = via.q;
      }
      const IkResult r = ik_->Solve(spec.arm.pose, q, ik);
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

  return outcome;
}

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
  const Eigen::Isometry3d X_WO = ObjectPose(plan, object);
  world.PlaceObject(object, X_WO);
  World::SeedOdeRandom(plan.ode_seed);

  ActionScript script;
  ReachVariation variation;
  outcome = PrepareAttempt(plan, X_WO, world.TcpPose(Tcp::kPalm), ShoulderPosition(world),
                           &script, &variation);
  if (outcome.failure != FailureCause::kNone) return outcome;
  const Eigen::Isometry3d X_WT_home = world.TcpPose(Tcp::kPalm);

  ActionRunner runner(std::move(script), X_WT_home, hand_open);
  logger_.BeginTrial(Rng(plan.trial_seed, static_cast<std::uint64_t>(plan.trial)).DeriveSeed(kSensorSalt),
                     plan.trial);
  const IkOptions ik_free = PathIkOptions(options_);
  const IkOptions ik_held = HoldingSpin(ik_free);
  ArmVector q_target = q_home_;
  FingerVector finger_target = q_open;
  std::vector<float> row(kColumnCount);
  const int action = static_cast<int>(plan.action);
  const int grasp = static_cast<int>(plan.grasp);

  // The elbow's per-trial swivel, reached over the first phase's arm motion.
  const double swivel = variation.swivel_rad;
  const double swivel_duration = runner.script().phases.front().arm.duration;

  for (int frame = 0;; ++frame) {
    const double t = frame * kFramePeriod;
    SensedState sensed;
    sensed.time = t;
    sensed.X_WT = world.TcpPose(Tcp::kPalm);
    sensed.p_WO = world.ObjectPose().translation();
    const HandContacts& contacts = world.HandObjectContacts();
    sensed.object_contact = contacts.any();
    sensed.grasp_contact =
        plan.grasp == GraspKind::kPrecision ? contacts.pinch() : contacts.grasp();
    sensed.channel_contact = {contacts.touches(HandPart::kThumb),
                              contacts.touches(HandPart::kThumb),
                              contacts.touches(HandPart::kIndex),
                              contacts.touches(HandPart::kMiddle) ||
                                  contacts.touches(HandPart::kPinky)};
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
    if (frame_observer_) frame_observer_(world, frame, runner.phase());

    // The next frame's targets.
    const ControlCommand command = runner.CommandAt(t + kFramePeriod);
    const IkResult ik =
        ik_->Solve(command.X_WT, q_target, runner.holding_spin() ? ik_held : ik_free);
    if (!WithinPathTolerance(ik, options_)) {
      outcome.failure = FailureCause::kTargetUnreachable;
      std::ostringstream reason;
      reason << PhaseName(runner.phase()) << ": path point unreachable at frame " << frame
             << " (position error " << ik.position_error_m << " m)";
      outcome.reason = reason.str();
      break;
    }
    ArmVector q_next = ik.q;
    if (swivel != 0.0 && runner.phase_index() == 0 && swivel_duration > 0.0) {
      const double ds = MinJerk((t + kFramePeriod) / swivel_duration) - MinJerk(t / swivel_duration);
      q_next = (q_next + swivel * ds * PalmTaskNullSpace(model_, q_next))
                   .cwiseMax(model_.arm_lower())
                   .cwiseMin(model_.arm_upper());
    }
    const FingerVector finger_next = FingerTargets(ClampSynergy(command.hand));
    const ArmVector dq_ff = (q_next - q_target) * kFrameRate;
    for (int s = 1; s <= steps_per_frame_; ++s) {
      const double w = static_cast<double>(s) / steps_per_frame_;
      world.SetArmTargets(q_target + w * (q_next - q_target), dq_ff);
      world.SetFingerTargets(finger_target + w * (finger_next - finger_target));
      world.Step();
    }
    q_target = q_next;
    finger_target = finger_next;
    if (world.faulted()) {
      outcome.failure = FailureCause::kPhysicsFault;
      outcome.reason = world.fault().reason;
      break;
    }
  }
  if (outcome.failure != FailureCause::kNone)
    outcome.failed_phase = static_cast<int>(runner.phase());
  outcome.visited = runner.visited();
  return outcome;
}

TrialResult TrialRunner::Run(std::uint64_t run_seed, std::int64_t trial) {
  TrialResult result;
  std::ostringstream causes;
  for (int attempt = 0; attempt < options_.max_attempts; ++attempt) {
    TrialPlan plan = PlanTrial(run_seed, trial, attempt, AllObjects(), region_);
    // Some object and grasp pairs fail often (a flat disc in a precision pinch): after
    // half the attempts, the grasping actions switch to the other grasp if the object
    // allows it (the trial keeps its action and object; its grasp label follows).
    if (attempt >= options_.max_attempts / 2 &&
        (plan.grasp == GraspKind::kPower || plan.grasp == GraspKind::kPrecision)) {
      const ObjectSpec& object = AllObjects()[static_cast<std::size_t>(plan.object)];
      if (plan.grasp == GraspKind::kPower && object.allows_precision) {
        plan.grasp = GraspKind::kPrecision;
      } else if (plan.grasp == GraspKind::kPrecision && object.allows_power) {
        plan.grasp = GraspKind::kPower;
      }
    }
    if (options_.simulator.reachable_sampling.enabled) {
      result.pose_resamples += SampleReachablePose(&plan);
    }
    const AttemptOutcome outcome = RunAttempt(plan, &result);
    if (outcome.failure == FailureCause::kNone) {
      result.plan = plan;
      return result;
    }
    ++result.failures[static_cast<int>(outcome.failure)];
    ++result.failure_phases[static_cast<std::size_t>(outcome.failure)]
                           [static_cast<std::size_t>(outcome.failed_phase)];
    causes << "\n  attempt " << attempt << ": " << FailureCauseName(outcome.failure) << ": "
           << outcome.reason;
  }
  std::ostringstream message;
  const TrialPlan first = PlanTrial(run_seed, trial, 0, AllObjects(), region_);
  message << "trial " << trial << " (" << ActionName(first.action) << ", "
          << AllObjects()[static_cast<std::size_t>(first.object)].name << ", "
          << GraspName(first.grasp) << ") failed " << options_.max_attempts
          << " attempts:" << causes.str();
  throw InternalError(message.str());
}

}  // namespace nicobench::sim
