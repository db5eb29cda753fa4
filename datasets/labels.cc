#include "datasets/labels.h"

#include "core/common/check.h"

namespace nicobench {
namespace {

constexpr std::array<std::string_view, kActionCount> kActions = {"pick", "eat",   "place", "push",
                                                                 "tap",  "point", "wave"};

constexpr std::array<std::string_view, kPhaseCount> kPhases = {
    "preshape",    "move-to-grasp", "closing",       "lift",           "pick-hold",
    "pick-return", "move-to-eat",   "eat-hold",      "open-after-eat", "transport",
    "lower",       "release",       "place-retract", "move-to-push",   "push-contact",
    "push",        "push-retract",  "move-to-tap",   "tap-down",       "tap-up",
    "tap-retract", "move-to-point", "point-hold",    "point-retract",  "raise-arm",
    "wave",        "lower-arm"};

constexpr std::array<std::string_view, kGraspCount> kGrasps = {"power", "precision", "push",
                                                               "tap",   "point",     "wave"};

template <size_t N>
std::vector<std::string> ToList(const std::array<std::string_view, N>& names) {
  return std::vector<std::string>(names.begin(), names.end());
}

template <size_t N>
int IndexIn(const std::array<std::string_view, N>& names, std::string_view name,
            std::string_view what) {
  for (size_t i = 0; i < N; ++i) {
    if (names[i] == name) return static_cast<int>(i);
  }
  std::string expected;
  for (size_t i = 0; i < N; ++i) expected += (i ? ", " : "") + std::string(names[i]);
  NB_THROW_UNLESS(false, what << ": expected one of " << expected << "; got '" << name << "'");
  return -1;
}

}  // namespace

const std::array<std::string_view, kActionCount>& ActionNames() { return kActions; }
const std::array<std::string_view, kPhaseCount>& PhaseNames() { return kPhases; }
const std::array<std::string_view, kGraspCount>& GraspNames() { return kGrasps; }
std::vector<std::string> ActionNameList() { return ToList(kActions); }
std::vector<std::string> PhaseNameList() { return ToList(kPhases); }
std::vector<std::string> GraspNameList() { return ToList(kGrasps); }

int ActionIndex(std::string_view name) { return IndexIn(kActions, name, "action"); }
int PhaseIndex(std::string_view name) { return IndexIn(kPhases, name, "phase"); }
int GraspIndex(std::string_view name) { return IndexIn(kGrasps, name, "grasp"); }

const std::vector<int>& PhaseSequence(int action) {
  NB_DEMAND(action >= 0 && action < kActionCount);
  static const std::array<std::vector<int>, kActionCount> sequences = [] {
    auto seq = [](std::initializer_list<std::string_view> names) {
      std::vector<int> indices;
      for (auto name : names) indices.push_back(PhaseIndex(name));
      return indices;
    };
    return std::array<std::vector<int>, kActionCount>{
        seq({"preshape", "move-to-grasp", "closing", "lift", "pick-hold", "pick-return"}),
        seq({"preshape", "move-to-grasp", "closing", "move-to-eat", "eat-hold", "open-after-eat"}),
        seq({"preshape", "move-to-grasp", "closing", "lift", "transport", "lower", "release",
             "place-retract"}),
        seq({"preshape", "move-to-push", "push-contact", "push", "push-retract"}),
        seq({"preshape", "move-to-tap", "tap-down", "tap-up", "tap-retract"}),
        seq({"preshape", "move-to-point", "point-hold", "point-retract"}),
        seq({"preshape", "raise-arm", "wave", "lower-arm"})};
  }();
  return sequences[action];
}

const std::vector<int>& AllowedGrasps(int action) {
  NB_DEMAND(action >= 0 && action < kActionCount);
  static const std::array<std::vector<int>, kActionCount> grasps = {
      std::vector<int>{0, 1}, std::vector<int>{0, 1}, std::vector<int>{0, 1}, std::vector<int>{2},
      std::vector<int>{3},    std::vector<int>{4},    std::vector<int>{5}};
  return grasps[action];
}

}  // namespace nicobench
