// The sizes of the label vocabularies of datasets/FORMAT.md: 7 actions, 27 phases, 6 grasps.
// They live in core, the lowest layer, so that the ESN (core), the dataset reader and the
// simulator size their arrays from one definition; datasets/labels.h adds the names.
#pragma once

namespace nicobench {

inline constexpr int kActionCount = 7;
inline constexpr int kPhaseCount = 27;
inline constexpr int kGraspCount = 6;

}  // namespace nicobench
