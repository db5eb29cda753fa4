// Restoring a logged frame (one 108-column row of the dataset, datasets/schema.h) to the
// state the renderer draws, and choosing which frames of a trial to draw.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "sim/render/robot_scene.h"

namespace nicobench::render {

// The state logged in `row` (108 floats in schema order): q_<arm joint> and q_<finger
// joint> (degrees, converted to radians), obj_pos_{x,y,z} (m) and obj_quat_{w,x,y,z}
// (normalised here; float32 storage leaves it slightly off unit length).
// `object` is the trial's object (nullptr: none drawn).
// @throws InputError if the row does not have 108 values, holds a non-finite angle or
// pose, or a quaternion of (near) zero length.
RobotState StateFromFrame(std::span<const float> row, const sim::ObjectSpec* object);

// The frame offsets (0-based within the trial) where each phase run begins: frame 0 and
// every frame whose phase differs from the previous one. One entry per phase of the
// action's sequence for a well-formed trial. @pre phases non-empty.
std::vector<int> PhaseStartFrames(std::span<const std::int32_t> phases);

// The frames chosen by a --frames value for a trial of phases.size() frames:
//   "all"            every frame
//   "phase-starts"   PhaseStartFrames
//   "3,10,42"        the listed offsets, in the given order
// @throws InputError ("frames: expected ..., got ...") for anything else, a negative
// number, or an offset >= the trial's length (naming the length).
std::vector<int> SelectFrames(std::string_view spec, std::span<const std::int32_t> phases);

}  // namespace nicobench::render
