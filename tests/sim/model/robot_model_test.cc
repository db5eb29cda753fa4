#include "sim/model/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "core/common/check.h"
#include "sim/world/objects.h"

namespace nicobench::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

std::string DefaultUrdfText() {
  std::ifstream in(DefaultUrdfPath());
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Replaces the first occurrence of `from` (which must exist) by `to`.
std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

std::string ErrorOf(const std::string& xml) {
  try {
    RobotModel::FromUrdfString(xml, "inline.urdf");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotModel, LoadsSixArmAndThirteenFingerJointsWithTheFactsLimits) {
  const RobotModel& model = DefaultRobotModel();
  EXPECT_EQ(model.num_links(), 20);
  EXPECT_EQ(model.num_joints(), 19);
  // Real-robot limits, degrees (shared/nico-kinematics.md).
  const double arm[6][2] = {{-75, 55}, {-30, 100}, {-118, 87}, {-100, 0}, {-80, 80}, {0, 50}};
  for (int i = 0; i < kNumArmJoints; ++i) {
    const Joint& joint = model.joints()[model.arm_joints()[i]];
    EXPECT_EQ(joint.name, kArmJointNames[i]);
    EXPECT_NEAR(model.arm_lower()[i], arm[i][0] * kDeg, 1e-6) << joint.name;
    EXPECT_NEAR(model.arm_upper()[i], arm[i][1] * kDeg, 1e-6) << joint.name;
  }
  const double finger[13][2] = {{-50, 70}, {-60, 0}, {-15, 0}, {-15, 0}, {0, 60}, {0, 60}, {0, 60},
                                {0, 60},   {0, 60},  {0, 60},  {0, 60},  {0, 60}, {0, 60}};
  for (int i = 0; i < kNumFingerJoints; ++i) {
    const Joint& joint = model.joints()[model.finger_joints()[i]];
    EXPECT_EQ(joint.name, kFingerJointNames[i]);
    EXPECT_EQ(joint.finger_index, i);
    EXPECT_NEAR(model.finger_lower()[i], finger[i][0] * kDeg, 1e-6) << joint.name;
    EXPECT_NEAR(model.finger_upper()[i], finger[i][1] * kDeg, 1e-6) << joint.name;
  }
}

TEST(RobotModel, ArmAxesAndOriginsAreTheFacts) {
  const RobotModel& model = DefaultRobotModel();
  const Joint& shoulder_y = model.joints()[model.JointIndex("r_shoulder_y")];
  EXPECT_TRUE(shoulder_y.axis.isApprox(Eigen::Vector3d(0, -1, 0)));
  EXPECT_TRUE(shoulder_y.X_PJ.translation().isApprox(Eigen::Vector3d(0.026211, -0.018056, 0.037)));
  const Joint& wrist_x = model.joints()[model.JointIndex("r_wrist_x")];
  EXPECT_TRUE(wrist_x.axis.isApprox(Eigen::Vector3d(1, 0, 0)));
  const Eigen::AngleAxisd roll(wrist_x.X_PJ.linear());
  EXPECT_NEAR(roll.angle(), 0.433097, 1e-6);
  EXPECT_TRUE(roll.axis().isApprox(Eigen::Vector3d(-1, 0, 0), 1e-6));
}

TEST(RobotModel, MimicTagsRecordTheSynergyCouplings) {
  const RobotModel& model = DefaultRobotModel();
  auto mimic = [&](const char* name) { return model.joints()[model.JointIndex(name)]; };
  EXPECT_EQ(mimic("r_thumb_3").mimic_joint, "r_thumb_2");
  EXPECT_DOUBLE_EQ(mimic("r_thumb_3").mimic_multiplier, 0.25);
  EXPECT_EQ(mimic("r_thumb_4").mimic_joint, "r_thumb_2");
  EXPECT_DOUBLE_EQ(mimic("r_thumb_4").mimic_multiplier, 0.25);
  for (const char* name : {"r_index_2", "r_index_3"}) {
    EXPECT_EQ(mimic(name).mimic_joint, "r_index_1");
    EXPECT_DOUBLE_EQ(mimic(name).mimic_multiplier, 1.0);
  }
  for (const char* name : {"r_middle_2", "r_middle_3", "r_pinky_1", "r_pinky_2", "r_pinky_3"}) {
    EXPECT_EQ(mimic(name).mimic_joint, "r_middle_1") << name;
    EXPECT_DOUBLE_EQ(mimic(name).mimic_multiplier, 1.0);
  }
  for (const char* name : {"r_thumb_1", "r_thumb_2", "r_index_1", "r_middle_1"}) {
    EXPECT_EQ(mimic(name).mimic_joint, "") << name;
  }
}

TEST(RobotModel, InertiasAreComputedFromTheCollisionPrimitives) {
  const RobotModel& model = DefaultRobotModel();
  int single_primitive_links = 0;
  for (int l = 1; l < model.num_links(); ++l) {
    const Link& link = model.links()[l];
    ASSERT_FALSE(link.collisions.empty()) << link.name;
    EXPECT_GT(link.inertial.mass_kg, 0.001) << link.name << ": grams, not milligrams";
    if (link.collisions.size() != 1) continue;
    ++single_primitive_links;
    // One primitive: the centre of mass is its centre and the inertia its own, rotated.
    const CollisionPrimitive& c = link.collisions.front();
    EXPECT_TRUE(link.inertial.p_LCm.isApprox(c.X_LG.translation(), 1e-5)) << link.name;
    const Eigen::Matrix3d expected =
        c.X_LG.linear() * PrimitiveInertia(c, link.inertial.mass_kg) * c.X_LG.linear().transpose();
    EXPECT_LT((link.inertial.I_Cm - expected).norm(), 1e-4 * expected.norm() + 1e-10) << link.name;
  }
  EXPECT_EQ(single_primitive_links, 19);
  EXPECT_GT(model.moving_mass_kg(), 0.8);
  EXPECT_LT(model.moving_mass_kg(), 1.5);
}

TEST(RobotModel, ColourGroupsAndTcps) {
  const RobotModel& model = DefaultRobotModel();
  EXPECT_EQ(model.links()[0].name, "torso");
  EXPECT_EQ(model.links()[0].colour, ColourGroup::kBody);
  EXPECT_EQ(model.links()[model.LinkIndex("r_upper_arm")].colour, ColourGroup::kArm);
  EXPECT_EQ(model.links()[model.palm_link()].colour, ColourGroup::kHand);
  EXPECT_EQ(model.tcp(Tcp::kPalm).link, model.palm_link());
  EXPECT_EQ(model.tcp(Tcp::kIndexTip).link, model.LinkIndex("r_index_distal"));
  // Finger tips are the end of the 16 mm distal segment.
  EXPECT_TRUE(model.tcp(Tcp::kIndexTip).X_LT.translation().isApprox(Eigen::Vector3d(0, 0, -0.016)));
  EXPECT_EQ(TcpName(Tcp::kMiddleTip), "middle_tip");
  // Capsules are recognised by their collision name.
  EXPECT_EQ(model.links()[model.LinkIndex("r_upper_arm")].collisions[0].shape, ShapeType::kCapsule);
  EXPECT_EQ(model.links()[model.palm_link()].collisions[0].shape, ShapeType::kBox);
}

TEST(RobotModel, PassesCheckUrdf) {
  if (std::system("command -v check_urdf > /dev/null 2>&1") != 0) {
    GTEST_SKIP() << "check_urdf (liburdfdom-tools) is not installed";
  }
  const std::string command = "check_urdf " + DefaultUrdfPath().string() + " > /dev/null 2>&1";
  EXPECT_EQ(std::system(command.c_str()), 0);
}

TEST(RobotModel, MissingFileNamesThePath) {
  try {
    RobotModel::Load("/nonexistent/nico.urdf");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/nico.urdf"), std::string::npos);
  }
}

TEST(RobotModel, MalformedXmlNamesTheSource) {
  const std::string error = ErrorOf("<robot name='x'><link name='a'></robot>");
  EXPECT_NE(error.find("inline.urdf"), std::string::npos) << error;
  EXPECT_NE(error.find("malformed"), std::string::npos) << error;
}

// A multi-byte sequence cut off at the end made TinyXML read past the text (fuzz
// urdf_loader): such text is refused before the parser sees it.
TEST(RobotModel, TextThatIsNotUtf8IsRefusedBeforeParsing) {
  const std::string error = ErrorOf(
      "<?xml version='1.0'?>\n<robot name='x'>\xf2"
      "7");
  EXPECT_NE(error.find("inline.urdf: malformed URDF: byte 38 is not UTF-8 text"), std::string::npos)
      << error;
}

TEST(RobotModel, UnsupportedJointTypeNamesTheJoint) {
  const std::string xml = Replace(DefaultUrdfText(), "<joint name=\"r_index_2\" type=\"revolute\">",
                                  "<joint name=\"r_index_2\" type=\"prismatic\">");
  const std::string error = ErrorOf(xml);
  EXPECT_NE(error.find("joint 'r_index_2'"), std::string::npos) << error;
  EXPECT_NE(error.find("unsupported"), std::string::npos) << error;
}

TEST(RobotModel, MissingInertialNamesTheLink) {
  std::string xml = DefaultUrdfText();
  const auto link = xml.find("<link name=\"r_wrist\">");
  ASSERT_NE(link, std::string::npos);
  const auto begin = xml.find("<inertial>", link);
  const auto end = xml.find("</inertial>", link) + std::string("</inertial>").size();
  xml.erase(begin, end - begin);
  const std::string error = ErrorOf(xml);
  EXPECT_NE(error.find("link 'r_wrist'"), std::string::npos) << error;
  EXPECT_NE(error.find("<inertial>"), std::string::npos) << error;
}

TEST(RobotModel, MissingControllerJointNamesIt) {
  std::string xml = DefaultUrdfText();
  // Renaming r_wrist_z leaves a valid URDF without a joint the arm controller needs.
  xml = Replace(xml, "<joint name=\"r_wrist_z\"", "<joint name=\"r_wrist_twist\"");
  const std::string error = ErrorOf(xml);
  EXPECT_NE(error.find("joint 'r_wrist_z'"), std::string::npos) << error;
}

TEST(RobotModel, NonPositiveMassIsRejected) {
  const std::string xml =
      Replace(DefaultUrdfText(), "<mass value=\"0.008\"/>", "<mass value=\"0\"/>");
  const std::string error = ErrorOf(xml);
  EXPECT_NE(error.find("<mass>"), std::string::npos) << error;
}

}  // namespace
}  // namespace nicobench::sim
