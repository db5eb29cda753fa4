#include "sim/control/hand_synergy.h"

#include <algorithm>
#include <cmath>

#include "core/common/check.h"

namespace nicobench::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

void CheckRange(const char* name, double value, double lo, double hi) {
  NB_THROW_UNLESS(std::isfinite(value) && value >= lo - 1e-9 && value <= hi + 1e-9,
                  "synergy " << name << ": expected a value in [" << lo << ", " << hi
                             << "] degrees, got " << value);
}

}  // namespace

FingerVector FingerTargets(const Synergy& s) {
  CheckRange("thumb_rotation", s.thumb_rotation, kThumbRotationMin, kThumbRotationMax);
  CheckRange("thumb_curl", s.thumb_curl, kThumbCurlMin, kThumbCurlMax);
  CheckRange("index_closure", s.index_closure, kClosureMin, kClosureMax);
  CheckRange("finger_closure", s.finger_closure, kClosureMin, kClosureMax);
  FingerVector q;
  // Vocabulary order: thumb_1..4, index_1..3, middle_1..3, pinky_1..3.
  q << s.thumb_rotation, s.thumb_curl, s.thumb_curl / 4.0, s.thumb_curl / 4.0,  //
      s.index_closure, s.index_closure, s.index_closure,                        //
      s.finger_closure, s.finger_closure, s.finger_closure,                     //
      s.finger_closure, s.finger_closure, s.finger_closure;
  return q * kDegToRad;
}

Synergy ClampSynergy(const Synergy& s) {
  return Synergy{std::clamp(s.thumb_rotation, kThumbRotationMin, kThumbRotationMax),
                 std::clamp(s.thumb_curl, kThumbCurlMin, kThumbCurlMax),
                 std::clamp(s.index_closure, kClosureMin, kClosureMax),
                 std::clamp(s.finger_closure, kClosureMin, kClosureMax)};
}

Synergy Interpolate(const Synergy& a, const Synergy& b, double t) {
  t = std::clamp(t, 0.0, 1.0);
  return Synergy{a.thumb_rotation + t * (b.thumb_rotation - a.thumb_rotation),
                 a.thumb_curl + t * (b.thumb_curl - a.thumb_curl),
                 a.index_closure + t * (b.index_closure - a.index_closure),
                 a.finger_closure + t * (b.finger_closure - a.finger_closure)};
}

std::string_view HandConfigurationName(HandConfiguration configuration) {
  switch (configuration) {
    case HandConfiguration::kOpen:
      return "open";
    case HandConfiguration::kPower:
      return "power";
    case HandConfiguration::kPrecision:
      return "precision";
    case HandConfiguration::kPush:
      return "push";
    case HandConfiguration::kTap:
      return "tap";
    case HandConfiguration::kPoint:
      return "point";
    case HandConfiguration::kWave:
      return "wave";
  }
  return "?";
}

Synergy SynergyFor(HandConfiguration configuration) {
  switch (configuration) {
    case HandConfiguration::kOpen:
      return {20.0, 0.0, 0.0, 0.0};
    case HandConfiguration::kPower:
      // Thumb opposed and curled, all fingers wrapped.
      return {60.0, -45.0, 55.0, 55.0};
    case HandConfiguration::kPrecision:
      // Thumb opposed to the index; the fingers that take no part in the pinch stay
      // extended in the palm plane. Curled (55 deg, as before) their middle knuckles stood
      // 29 mm in front of the palm, level with the pinch point (30 mm): on the final
      // approach along the palm normal they struck a disc or the dumbbell's balls first
      // and held the pinch 1-2 cm short of the object. Extended they stay behind the
      // palm surface (the closure of the range that protrudes least; a test checks it).
      // In a pad-to-pad pinch the other digits do not take part in the grasp (Feix et
      // al. 2016, IEEE Trans Hum-Mach Syst 46:66, palmar and tip pinch).
      return {32.5, -14.0, 38.0, 0.0};
    case HandConfiguration::kPush:
      // Flat hand, thumb alongside the palm.
      return {0.0, 0.0, 0.0, 0.0};
    case HandConfiguration::kTap:
      // Index slightly flexed for tapping with its tip, the others curled, thumb tucked.
      return {40.0, -30.0, 10.0, 55.0};
    case HandConfiguration::kPoint:
      // Index straight, the others closed, thumb folded over them.
      return {50.0, -50.0, 0.0, 60.0};
    case HandConfiguration::kWave:
      // Open hand with the thumb spread away from the palm.
      return {-30.0, 0.0, 0.0, 0.0};
  }
  return {};
}

}  // namespace nicobench::sim
