// Label vocabularies (fixed in datasets/FORMAT.md): the 7 actions, the 27 phases,
// the 6 grasps, each action's phase sequence and the grasps each action may use. Label
// arrays in dataset files hold 0-based indices into these lists. Object names come from
// the simulator (sim/world/objects) and travel with the data. The counts (kActionCount,
// kPhaseCount, kGraspCount) come from core/common/label_counts.h.
#pragma once

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "core/common/label_counts.h"

namespace nicobench {

enum class Action { kPick = 0, kEat, kPlace, kPush, kTap, kPoint, kWave };
enum class Grasp { kPower = 0, kPrecision, kPush, kTap, kPoint, kWave };

// Names in index order: "pick".."wave", "preshape".."lower-arm", "power".."wave".
const std::array<std::string_view, kActionCount>& ActionNames();
const std::array<std::string_view, kPhaseCount>& PhaseNames();
const std::array<std::string_view, kGraspCount>& GraspNames();
// The same as std::vector<std::string> (for HDF5 string lists).
std::vector<std::string> ActionNameList();
std::vector<std::string> PhaseNameList();
std::vector<std::string> GraspNameList();

// Index of a name. @throws InputError naming the vocabulary if unknown.
int ActionIndex(std::string_view name);
int PhaseIndex(std::string_view name);
int GraspIndex(std::string_view name);

// The phases of `action` in execution order, as phase indices (e.g. wave: 0 24 25 26).
// @pre 0 <= action < kActionCount.
const std::vector<int>& PhaseSequence(int action);
// Grasp indices `action` may use: pick/eat/place {power, precision}; the others their own.
// @pre 0 <= action < kActionCount.
const std::vector<int>& AllowedGrasps(int action);

}  // namespace nicobench
