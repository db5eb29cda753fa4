#include "sim/render/frame_state.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "core/common/check.h"
#include "datasets/schema.h"

namespace nicobench::render {
namespace {

TEST(FrameStateTest, ColumnOrderMatchesTheModelsJointOrder) {
  for (int j = 0; j < sim::kNumArmJoints; ++j) {
    EXPECT_EQ(Columns()[static_cast<std::size_t>(col::kArmJointAnglesBegin + j)].name,
              "q_" + std::string(sim::kArmJointNames[static_cast<std::size_t>(j)]));
  }
  for (int j = 0; j < sim::kNumFingerJoints; ++j) {
    EXPECT_EQ(Columns()[static_cast<std::size_t>(col::kFingerAngles + j)].name,
              "q_" + std::string(sim::kFingerJointNames[static_cast<std::size_t>(j)]));
  }
  EXPECT_EQ(Columns()[col::kObjPos].name, "obj_pos_x");
  EXPECT_EQ(Columns()[col::kObjQuat].name, "obj_quat_w");
}

TEST(FrameStateTest, RestoresDegreesAsRadiansAndNormalisesTheQuaternion) {
  std::vector<float> row(kColumnCount, 0.0F);
  for (int j = 0; j < 6; ++j)
    row[static_cast<std::size_t>(col::kArmJointAnglesBegin + j)] = 10.0F * (j + 1);
  for (int j = 0; j < 13; ++j) row[static_cast<std::size_t>(col::kFingerAngles + j)] = -2.0F * j;
  row[col::kObjPos] = 0.3F;
  row[col::kObjPos + 1] = -0.1F;
  row[col::kObjPos + 2] = 0.55F;
  // 90 degrees about z, scaled by 1.001 as float storage might leave it.
  const float h = static_cast<float>(std::sqrt(0.5) * 1.001);
  row[col::kObjQuat] = h;
  row[col::kObjQuat + 3] = h;
  const RobotState state = StateFromFrame(row, nullptr);
  for (int j = 0; j < 6; ++j)
    EXPECT_NEAR(state.q_arm[j], 10.0 * (j + 1) * std::numbers::pi / 180.0, 1e-6);
  for (int j = 0; j < 13; ++j)
    EXPECT_NEAR(state.q_finger[j], -2.0 * j * std::numbers::pi / 180.0, 1e-6);
  EXPECT_TRUE(state.X_WO.translation().isApprox(Eigen::Vector3d(0.3, -0.1, 0.55), 1e-6));
  EXPECT_TRUE(
      (state.X_WO.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-6));
  EXPECT_NEAR(state.X_WO.linear().determinant(), 1.0, 1e-9);
}

TEST(FrameStateTest, BadRowsAreInputErrors) {
  EXPECT_THROW(StateFromFrame(std::vector<float>(107, 0.0F), nullptr), InputError);
  std::vector<float> zero_quaternion(kColumnCount, 0.0F);
  EXPECT_THROW(StateFromFrame(zero_quaternion, nullptr), InputError);
  std::vector<float> nan_angle(kColumnCount, 0.0F);
  nan_angle[col::kObjQuat] = 1.0F;
  nan_angle[col::kArmJointAnglesBegin + 2] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(StateFromFrame(nan_angle, nullptr), InputError);
}

TEST(FrameStateTest, PhaseStartsAreTheFirstFrameOfEveryRun) {
  const std::vector<std::int32_t> phases = {0, 0, 0, 24, 24, 25, 25, 25, 26};
  EXPECT_EQ(PhaseStartFrames(phases), (std::vector<int>{0, 3, 5, 8}));
  EXPECT_EQ(PhaseStartFrames(std::vector<std::int32_t>{5}), std::vector<int>{0});
}

TEST(FrameStateTest, SelectFramesParsesEveryForm) {
  const std::vector<std::int32_t> phases = {0, 0, 1, 1, 2};
  EXPECT_EQ(SelectFrames("all", phases), (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(SelectFrames("phase-starts", phases), (std::vector<int>{0, 2, 4}));
  EXPECT_EQ(SelectFrames("4,0,2", phases), (std::vector<int>{4, 0, 2}));
  EXPECT_EQ(SelectFrames("3", phases), std::vector<int>{3});
  for (const char* bad : {"", "1,,2", "x", "1.5", "-1", "2,", "phase_starts"}) {
    EXPECT_THROW(SelectFrames(bad, phases), InputError) << bad;
  }
  try {
    SelectFrames("1,5", phases);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("5 frames"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace nicobench::render
