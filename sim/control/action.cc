#include "sim/control/action.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <utility>

#include "core/common/check.h"
#include "datasets/labels.h"

namespace nicobench::sim {
namespace {

constexpr std::array<std::string_view, kFailureCauseCount> kFailureNames = {
    "none", "object_dropped", "target_unreachable", "timeout", "physics_fault"};

// Smooth 0 -> 1 -> 0 envelope for oscillations: ramps of `ramp` seconds at both ends.
double Envelope(double t, double duration, double ramp) {
  if (duration <= 0.0) return 0.0;
  ramp = std::min(ramp, 0.5 * duration);
  return MinJerk(t / ramp) * MinJerk((duration - t) / ramp);
}

}  // namespace

Eigen::Matrix3d WithSpinOf(const Eigen::Matrix3d& R_goal, const Eigen::Matrix3d& R_actual) {
  const Eigen::Vector3d z = R_goal.col(2);
  const Eigen::Vector3d x_goal = R_goal.col(0);
  Eigen::Vector3d x = R_actual.col(0);
  x -= x.dot(z) * z;
  if (x.norm() < 1e-9) return R_goal;
  const double spin = std::atan2(x_goal.cross(x).dot(z), x_goal.dot(x));
  return Eigen::AngleAxisd(spin, z).toRotationMatrix() * R_goal;
}

Eigen::Vector3d SpinCorrection(const Eigen::Matrix3d& R_goal, const Eigen::Matrix3d& R_actual,
                               const Eigen::Vector3d& p_T) {
  return (R_goal - WithSpinOf(R_goal, R_actual)) * p_T;
}

// Names come from the dataset vocabulary (datasets/labels.h), so there is one list.
std::string_view PhaseName(Phase phase) { return PhaseNames()[static_cast<int>(phase)]; }
std::string_view ActionName(ActionKind action) { return ActionNames()[static_cast<int>(action)]; }
std::string_view GraspName(GraspKind grasp) { return GraspNames()[static_cast<int>(grasp)]; }
std::string_view FailureCauseName(FailureCause cause) {
  return kFailureNames[static_cast<int>(cause)];
}

const std::vector<Phase>& PhaseSequence(ActionKind action) {
  using P = Phase;
  static const std::array<std::vector<Phase>, kActionCount> kSequences = {{
      {P::kPreshape, P::kMoveToGrasp, P::kClosing, P::kLift, P::kPickHold, P::kPickReturn},
      {P::kPreshape, P::kMoveToGrasp, P::kClosing, P::kMoveToEat, P::kEatHold, P::kOpenAfterEat},
      {P::kPreshape, P::kMoveToGrasp, P::kClosing, P::kLift, P::kTransport, P::kLower, P::kRelease,
       P::kPlaceRetract},
      {P::kPreshape, P::kMoveToPush, P::kPushContact, P::kPush, P::kPushRetract},
      {P::kPreshape, P::kMoveToTap, P::kTapDown, P::kTapUp, P::kTapRetract},
      {P::kPreshape, P::kMoveToPoint, P::kPointHold, P::kPointRetract},
      {P::kPreshape, P::kRaiseArm, P::kWave, P::kLowerArm},
  }};
  return kSequences[static_cast<int>(action)];
}

HandConfiguration HandConfigurationFor(GraspKind grasp) {
  switch (grasp) {
    case GraspKind::kPower:
      return HandConfiguration::kPower;
    case GraspKind::kPrecision:
      return HandConfiguration::kPrecision;
    case GraspKind::kPush:
      return HandConfiguration::kPush;
    case GraspKind::kTap:
      return HandConfiguration::kTap;
    case GraspKind::kPoint:
      return HandConfiguration::kPoint;
    case GraspKind::kWave:
      return HandConfiguration::kWave;
  }
  NB_DEMAND(false);
  return HandConfiguration::kOpen;
}

ActionRunner::ActionRunner(ActionScript script, const Eigen::Isometry3d& X_WT_initial,
                           const Synergy& hand_initial)
    : script_(std::move(script)), R_WT_sensed_(X_WT_initial.linear()) {
  NB_DEMAND(!script_.phases.empty());
  ControlCommand start;
  start.X_WT = X_WT_initial;
  start.hand = hand_initial;
  Enter(0, 0.0, start);
}

void ActionRunner::Enter(int index, double time, const ControlCommand& from) {
  index_ = index;
  phase_start_ = time;
  condition_since_ = -1.0;
  const PhaseSpec& spec = script_.phases[index];
  visited_.push_back(spec.label);

  Eigen::Isometry3d X_W_end = from.X_WT;
  switch (spec.arm.mode) {
    case ArmGoal::Mode::kHold:
      break;
    case ArmGoal::Mode::kAbsolute:
      X_W_end = spec.arm.pose;
      break;
    case ArmGoal::Mode::kRelative:
      X_W_end.translation() += spec.arm.pose.translation();
      break;
  }
  if (spec.arm.has_via && spec.arm.mode == ArmGoal::Mode::kAbsolute) {
    via_time_ = spec.arm.via_fraction * spec.arm.duration;
    via_segment_ = MinJerkPose(from.X_WT, spec.arm.via, via_time_);
    segment_ = MinJerkPose(spec.arm.via, X_W_end, spec.arm.duration - via_time_);
  } else {
    via_time_ = 0.0;
    segment_ = MinJerkPose(from.X_WT, X_W_end, spec.arm.duration);
  }
  holding_spin_ = false;
  if (spec.arm.fixed_spin && spec.arm.mode == ArmGoal::Mode::kAbsolute && via_time_ == 0.0) {
    HoldSpinFrom(from.X_WT, spec.arm.duration);
  }
  hand_start_ = from.hand;
  hand_end_ = spec.hand.keep ? from.hand : spec.hand.target;
  hand_duration_ = spec.hand.keep ? 0.0 : spec.hand.duration;
  hand_timing_ = spec.hand.timing;
  hand_synchronous_ = spec.hand.keep || hand_timing_ == SynchronousTiming();
  frozen_.fill(false);
  frozen_value_ = hand_end_;

  bow_offset_.setZero();
  if (spec.arm.lateral_bow_ratio != 0.0 && spec.arm.duration > 0.0) {
    // With a via point the bow curves the transport to it, as the arc does; the approach
    // from the via point to the goal stays straight, so the hand homes in along its
    // approach axis (the slow final phase of a human reach, Jeannerod 1984).
    const Eigen::Vector3d bow_end = via_time_ > 0.0 ? Eigen::Vector3d(spec.arm.via.translation())
                                                     : X_W_end.translation();
    const Eigen::Vector3d chord = bow_end - from.X_WT.translation();
    Eigen::Vector3d side = Eigen::Vector3d::UnitZ().cross(chord);
    side.z() = 0.0;
    if (side.norm() > 1e-9) {
      bow_offset_ = spec.arm.lateral_bow_ratio * chord.norm() * side.normalized();
    }
  }
}

void ActionRunner::HoldSpinFrom(const Eigen::Isometry3d& X_start, double duration) {
  // The free IK before chose a spin the command's rotation does not know: start from the
  // palm's measured spin, keeping the command's position and normal.
  Eigen::Isometry3d from = X_start;
  from.linear() = WithSpinOf(X_start.linear(), R_WT_sensed_);
  segment_ = MinJerkPose(from, segment_.end(), duration);
  holding_spin_ = true;
}

ControlCommand ActionRunner::CommandAt(double t) const {
  const PhaseSpec& spec = script_.phases[index_];
  const double tau = t - phase_start_;
  ControlCommand command;
  const double arc_duration = via_time_ > 0.0 ? via_time_ : spec.arm.duration;
  command.X_WT =
      (via_time_ > 0.0 && tau < via_time_) ? via_segment_.At(tau) : segment_.At(tau - via_time_);
  if (spec.arm.arc_height_m != 0.0 && arc_duration > 0.0) {
    const double s_arc = MinJerk(tau / arc_duration);
    command.X_WT.translation().z() += 4.0 * s_arc * (1.0 - s_arc) * spec.arm.arc_height_m;
  }
  if (spec.arm.oscillation_cycles > 0 && spec.arm.duration > 0.0) {
    const double clamped = std::clamp(tau, 0.0, spec.arm.duration);
    const double angle =
        2.0 * std::numbers::pi * spec.arm.oscillation_cycles * clamped / spec.arm.duration;
    // Ramps of a quarter cycle keep the start and end of the wave smooth.
    const double ramp = 0.25 * spec.arm.duration / spec.arm.oscillation_cycles;
    const double w = Envelope(clamped, spec.arm.duration, ramp) * std::sin(angle);
    command.X_WT.translation() += w * spec.arm.oscillation_amplitude_m * spec.arm.oscillation_axis;
    command.X_WT.linear() =
        Eigen::AngleAxisd(w * spec.arm.oscillation_amplitude_rad, spec.arm.oscillation_axis)
            .toRotationMatrix() *
        command.X_WT.linear();
  }
  if (!bow_offset_.isZero()) {
    const double s_bow = MinJerk(tau / arc_duration);
    command.X_WT.translation() += 4.0 * s_bow * (1.0 - s_bow) * bow_offset_;
  }
  if (!spec.arm.aim_point_T.isZero() && spec.arm.mode == ArmGoal::Mode::kAbsolute) {
    command.X_WT.translation() += MinJerk(tau / std::max(spec.arm.duration, 1e-9)) *
                                  SpinCorrection(segment_.end().linear(), R_WT_sensed_,
                                                 spec.arm.aim_point_T);
  }
  if (hand_synchronous_) {
    const double s = hand_duration_ > 0.0 ? MinJerk(tau / hand_duration_) : 1.0;
    command.hand = Interpolate(hand_start_, hand_end_, s);
  } else {
    command.hand = TimedInterpolate(hand_start_, hand_end_, hand_duration_, hand_timing_, tau);
  }
  for (int c = 0; c < kSynergyChannelCount; ++c) {
    if (!frozen_[static_cast<std::size_t>(c)]) continue;
    const auto channel = static_cast<SynergyChannel>(c);
    command.hand = WithChannel(command.hand, channel, ChannelValue(frozen_value_, channel));
  }
  return command;
}

bool ActionRunner::ExitHolds(const SensedState& state, double phase_time) {
  const PhaseSpec& spec = script_.phases[index_];
  const bool arm_done = phase_time >= spec.arm.duration;
  const bool hand_done = phase_time >= hand_duration_;
  bool condition = false;
  switch (spec.exit) {
    case ExitCondition::kMotionDone: {
      const double error = (state.X_WT.translation() - segment_.end().translation()).norm();
      condition = arm_done && hand_done && error <= spec.position_tolerance_m;
      break;
    }
    case ExitCondition::kGraspClosed:
      condition =
          state.grasp_contact && (hand_duration_ <= 0.0 || phase_time >= 0.5 * hand_duration_);
      break;
    case ExitCondition::kContact:
      condition = state.object_contact;
      break;
    case ExitCondition::kReleased:
      condition = hand_done && !state.grasp_contact;
      break;
  }
  if (!condition) {
    // Contact-type conditions must hold continuously through the hold.
    condition_since_ = -1.0;
    return false;
  }
  if (condition_since_ < 0.0) condition_since_ = state.time;
  // A small epsilon so a hold of k frames ends after exactly k ticks.
  return state.time - condition_since_ + 1e-9 >= spec.hold;
}

void ActionRunner::Update(const SensedState& state) {
  if (finished_ || failure_ != FailureCause::kNone) return;
  R_WT_sensed_ = state.X_WT.linear();
  const PhaseSpec& spec = script_.phases[index_];
  const double phase_time = state.time - phase_start_;

  if (spec.carrying) {
    const double distance = (state.p_WO - state.X_WT.translation()).norm();
    if (distance > spec.carry_distance_m) {
      failure_ = FailureCause::kObjectDropped;
      std::ostringstream reason;
      reason << PhaseName(spec.label) << ": object " << distance << " m from the palm (limit "
             << spec.carry_distance_m << " m)";
      failure_reason_ = reason.str();
      return;
    }
  }
  if (spec.arm.fixed_spin && spec.arm.mode == ArmGoal::Mode::kAbsolute && !holding_spin_ &&
      phase_time >= via_time_) {
    // The approach from the via point holds the spin; the transport to it leaves it free.
    HoldSpinFrom(spec.arm.via, spec.arm.duration - via_time_);
  }
  if (spec.hand.stop_on_contact && !spec.hand.keep) {
    // Fingers stop one by one: a channel whose digit touches the object holds its value.
    const Synergy now = CommandAt(state.time).hand;
    for (int c = 0; c < kSynergyChannelCount; ++c) {
      const auto i = static_cast<std::size_t>(c);
      if (frozen_[i] || !state.channel_contact[i]) continue;
      const auto channel = static_cast<SynergyChannel>(c);
      const double value = ChannelValue(now, channel);
      const double remaining = ChannelValue(hand_end_, channel) - value;
      const double squeeze = std::min(spec.hand.contact_squeeze_deg, std::abs(remaining));
      frozen_value_ = WithChannel(frozen_value_, channel,
                                  value + (remaining >= 0.0 ? squeeze : -squeeze));
      frozen_[i] = true;
    }
  }
  if (ExitHolds(state, phase_time)) {
    if (index_ + 1 == static_cast<int>(script_.phases.size())) {
      finished_ = true;
      return;
    }
    Enter(index_ + 1, state.time, CommandAt(state.time));
    return;
  }
  if (phase_time > spec.timeout) {
    failure_ = FailureCause::kTimeout;
    std::ostringstream reason;
    reason << PhaseName(spec.label) << ": exit condition not met within " << spec.timeout
           << " s (palm " << (state.X_WT.translation() - segment_.end().translation()).norm()
           << " m from the goal, contact " << state.object_contact << ", grasp contact "
           << state.grasp_contact << ")";
    failure_reason_ = reason.str();
  }
}

}  // namespace nicobench::sim
