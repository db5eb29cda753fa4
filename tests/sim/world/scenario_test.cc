// The scenario data: consistent with itself and with the robot it is built around.
#include "sim/world/scenario.h"

#include <gtest/gtest.h>

#include "sim/model/kinematics.h"
#include "sim/world/hand_contacts.h"

namespace nicobench::sim {
namespace {

TEST(Scenario, TableRegionAndHomeAreConsistent) {
  const Scenario& s = DefaultScenario();
  EXPECT_DOUBLE_EQ(s.table.top_height_m, s.table.centre_W.z() + s.table.size.z() / 2);
  // The object region lies on the table top.
  const double x0 = s.table.centre_W.x() - s.table.size.x() / 2;
  const double y0 = s.table.centre_W.y() - s.table.size.y() / 2;
  EXPECT_GE(s.object_region.x_min, x0);
  EXPECT_LE(s.object_region.x_max, x0 + s.table.size.x());
  EXPECT_GE(s.object_region.y_min, y0);
  EXPECT_LE(s.object_region.y_max, y0 + s.table.size.y());
  // Home is within the joint limits, its palm above the table top.
  const RobotModel& model = DefaultRobotModel();
  EXPECT_TRUE((s.home_configuration.array() >= model.arm_lower().array()).all());
  EXPECT_TRUE((s.home_configuration.array() <= model.arm_upper().array()).all());
  const Eigen::Isometry3d X =
      TcpPose(model, s.home_configuration, FingerVector::Zero(), Tcp::kPalm);
  EXPECT_GT(X.translation().z(), s.table.top_height_m + 0.15);
  // The mouth is above the table, in front of the torso.
  EXPECT_GT(s.mouth_position.z(), s.table.top_height_m);
  // The shorthands read the same struct.
  EXPECT_EQ(&Table(), &s.table);
  EXPECT_EQ(&ObjectRegion(), &s.object_region);
  EXPECT_EQ(HomeConfiguration(), s.home_configuration);
  EXPECT_EQ(MouthPosition(), s.mouth_position);
}

TEST(HandContacts, GraspNeedsTheThumbAndAnOpposingFinger) {
  HandContacts c;
  EXPECT_FALSE(c.grasp());
  c.part[static_cast<int>(HandPart::kThumb)] = true;
  EXPECT_FALSE(c.grasp());
  c.part[static_cast<int>(HandPart::kPalm)] = true;
  EXPECT_FALSE(c.grasp());
  for (HandPart finger : {HandPart::kIndex, HandPart::kMiddle, HandPart::kPinky}) {
    HandContacts g = c;
    g.part[static_cast<int>(finger)] = true;
    EXPECT_TRUE(g.grasp());
    g.part[static_cast<int>(HandPart::kThumb)] = false;
    EXPECT_FALSE(g.grasp());
  }
}

TEST(HandContacts, PinchNeedsTheThumbAndTheIndex) {
  HandContacts c;
  c.part[static_cast<int>(HandPart::kThumb)] = true;
  c.part[static_cast<int>(HandPart::kMiddle)] = true;
  EXPECT_TRUE(c.grasp());
  EXPECT_FALSE(c.pinch());
  c.part[static_cast<int>(HandPart::kIndex)] = true;
  EXPECT_TRUE(c.pinch());
  c.part[static_cast<int>(HandPart::kThumb)] = false;
  EXPECT_FALSE(c.pinch());
}

}  // namespace
}  // namespace nicobench::sim
