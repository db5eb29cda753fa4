// Hand synergy controller: 4 scalars (degrees) to the 13 finger joint targets, with the
// couplings of the NICO hand (shared/nico-kinematics.md, recorded as <mimic> in the URDF):
//   thumb_rotation s_r in [-50, 70]: r_thumb_1 = s_r
//   thumb_curl     s_c in [-60,  0]: r_thumb_2 = s_c, r_thumb_3 = r_thumb_4 = s_c / 4
//   index_closure  s_i in [  0, 60]: r_index_1 = r_index_2 = r_index_3 = s_i
//   finger_closure s_f in [  0, 60]: r_middle_1..3 = r_pinky_1..3 = s_f
// Positive closure curls a finger towards the palm; a negative thumb curl folds the thumb
// across the palm; a positive thumb rotation swings it in front of the palm (opposition).
#pragma once

#include <string_view>

#include "sim/model/robot_model.h"

namespace nicobench::sim {

// Synergy values in degrees (the real Bratislava NICO has one motor per synergy).
struct Synergy {
  double thumb_rotation = 20.0;
  double thumb_curl = 0.0;
  double index_closure = 0.0;
  double finger_closure = 0.0;

  bool operator==(const Synergy&) const = default;
};

// Ranges (degrees, inclusive).
inline constexpr double kThumbRotationMin = -50.0, kThumbRotationMax = 70.0;
inline constexpr double kThumbCurlMin = -60.0, kThumbCurlMax = 0.0;
inline constexpr double kClosureMin = 0.0, kClosureMax = 60.0;

// The 13 finger joint targets (rad, vocabulary order) for a synergy.
// @throws InputError naming the synergy when a value is NaN or outside its range.
FingerVector FingerTargets(const Synergy& synergy);

// The synergy clamped into its ranges.
Synergy ClampSynergy(const Synergy& synergy);

// Linear blend a + t (b - a), t in [0, 1] (clamped): the controller's way of moving
// between configurations.
Synergy Interpolate(const Synergy& a, const Synergy& b, double t);

// Named hand configurations: open; the two grasps of Pick/Eat/Place; and one each for the
// non-grasping actions (Push: flat hand, fingers extended together; Tap: index extended,
// others curled, thumb tucked; Point: index extended, others closed, thumb folded;
// Wave: open with the thumb abducted).
enum class HandConfiguration { kOpen, kPower, kPrecision, kPush, kTap, kPoint, kWave };
inline constexpr int kNumHandConfigurations = 7;

// "open", "power", "precision", "push", "tap", "point", "wave".
std::string_view HandConfigurationName(HandConfiguration configuration);

// The synergy of a named configuration (all within range).
// kPower / kPrecision are the fully closed grasps; the World's fingers stop on the object.
Synergy SynergyFor(HandConfiguration configuration);

}  // namespace nicobench::sim
