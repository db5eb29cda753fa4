// Which parts of the hand touched the object during one physics step, and the one test
// of a grasp contact that the grasp assist and the action state machines share.
#pragma once

#include <array>

namespace nicobench::sim {

// Hand parts that can touch the object.
enum class HandPart { kPalm, kThumb, kIndex, kMiddle, kPinky, kWrist };
inline constexpr int kNumHandParts = 6;

struct HandContacts {
  std::array<bool, kNumHandParts> part{};  // indexed by HandPart
  int num_contacts = 0;                    // contact points between hand and object
  bool any() const { return num_contacts > 0; }
  bool touches(HandPart p) const { return part[static_cast<int>(p)]; }
  // A grasp contact: the thumb and at least one opposing finger (index, middle or
  // pinky) touch the object, so it is pinched between them.
  bool grasp() const {
    return touches(HandPart::kThumb) &&
           (touches(HandPart::kIndex) || touches(HandPart::kMiddle) || touches(HandPart::kPinky));
  }
  // A pinch: the pads of the thumb and the index finger both touch the object (the
  // precision grip's opposition, Napier 1956); a curled middle finger under a thin object
  // does not make one.
  bool pinch() const { return touches(HandPart::kThumb) && touches(HandPart::kIndex); }
};

}  // namespace nicobench::sim
