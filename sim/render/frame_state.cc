#include "sim/render/frame_state.h"

#include <charconv>
#include <cmath>
#include <numbers>
#include <string>

#include "core/common/check.h"
#include "datasets/schema.h"

namespace nicobench::render {

RobotState StateFromFrame(std::span<const float> row, const sim::ObjectSpec* object) {
  NB_THROW_UNLESS(row.size() == static_cast<std::size_t>(kColumnCount),
                  "frame: expected " << kColumnCount << " columns, got " << row.size());
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  RobotState state;
  for (int j = 0; j < sim::kNumArmJoints; ++j) {
    state.q_arm[j] = kDegToRad * row[static_cast<std::size_t>(col::kArmJointAnglesBegin + j)];
  }
  for (int j = 0; j < sim::kNumFingerJoints; ++j) {
    state.q_finger[j] = kDegToRad * row[static_cast<std::size_t>(col::kFingerAngles + j)];
  }
  NB_THROW_UNLESS(
      state.q_arm.allFinite() && state.q_finger.allFinite(),
      "frame: joint angles: expected finite values, got q_arm (" << state.q_arm.transpose() << ")");
  const Eigen::Vector3d p(row[col::kObjPos], row[col::kObjPos + 1], row[col::kObjPos + 2]);
  Eigen::Quaterniond q(row[col::kObjQuat], row[col::kObjQuat + 1], row[col::kObjQuat + 2],
                       row[col::kObjQuat + 3]);
  NB_THROW_UNLESS(p.allFinite() && q.coeffs().allFinite(),
                  "frame: obj_pos / obj_quat: expected finite values");
  NB_THROW_UNLESS(q.norm() > 0.5,
                  "frame: obj_quat_{w,x,y,z}: expected a unit quaternion, got length " << q.norm());
  q.normalize();
  state.object = object;
  state.X_WO = Eigen::Isometry3d::Identity();
  state.X_WO.linear() = q.toRotationMatrix();
  state.X_WO.translation() = p;
  return state;
}

std::vector<int> PhaseStartFrames(std::span<const std::int32_t> phases) {
  NB_DEMAND(!phases.empty());
  std::vector<int> starts = {0};
  for (std::size_t k = 1; k < phases.size(); ++k) {
    if (phases[k] != phases[k - 1]) starts.push_back(static_cast<int>(k));
  }
  return starts;
}

std::vector<int> SelectFrames(std::string_view spec, std::span<const std::int32_t> phases) {
  const int length = static_cast<int>(phases.size());
  NB_THROW_UNLESS(length > 0, "frames: the trial has no frames");
  if (spec == "all") {
    std::vector<int> all(static_cast<std::size_t>(length));
    for (int k = 0; k < length; ++k) all[static_cast<std::size_t>(k)] = k;
    return all;
  }
  if (spec == "phase-starts") return PhaseStartFrames(phases);
  std::vector<int> frames;
  std::size_t pos = 0;
  while (pos <= spec.size()) {
    const std::size_t comma = std::min(spec.find(',', pos), spec.size());
    const std::string_view item = spec.substr(pos, comma - pos);
    int value = -1;
    const auto [end, error] = std::from_chars(item.data(), item.data() + item.size(), value);
    NB_THROW_UNLESS(
        !item.empty() && error == std::errc() && end == item.data() + item.size() && value >= 0,
        "frames: expected 'all', 'phase-starts' or a comma-separated list of frame numbers >= 0, "
        "got '"
            << spec << "'");
    NB_THROW_UNLESS(value < length, "frames: frame " << value << " is outside the trial ("
                                                       << length << " frames: 0.." << length - 1
                                                       << ")");
    frames.push_back(value);
    pos = comma + 1;
  }
  return frames;
}

}  // namespace nicobench::render
