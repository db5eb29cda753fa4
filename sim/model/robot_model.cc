#include "sim/model/robot_model.h"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <mutex>
#include <optional>
#include <sstream>
#include <utility>

#include "core/common/check.h"
#include "core/common/input_file.h"
#include "core/common/utf8_text.h"

#ifndef NICOBENCH_SOURCE_DIR
#error "NICOBENCH_SOURCE_DIR must be defined by the build"
#endif

namespace nicobench::sim {
namespace {

constexpr std::string_view kPalmLink = "r_palm";
constexpr std::array<std::string_view, 4> kTipLinks = {"r_thumb_distal", "r_index_distal",
                                                       "r_middle_distal", "r_pinky_distal"};

Eigen::Isometry3d ToIsometry(const urdf::Pose& pose) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Eigen::Quaterniond rotation(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z);
  X.linear() = rotation.normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

ColourGroup ColourOf(const urdf::Link& link) {
  for (const auto& visual : link.visual_array) {
    if (!visual) continue;
    if (visual->material_name == "arm") return ColourGroup::kArm;
    if (visual->material_name == "hand") return ColourGroup::kHand;
  }
  return ColourGroup::kBody;
}

CollisionPrimitive ToPrimitive(const urdf::Collision& collision, const std::string& source,
                               const std::string& link_name) {
  NB_THROW_UNLESS(collision.geometry != nullptr,
                  source << ": link '" << link_name << "': <collision> without <geometry>");
  CollisionPrimitive primitive;
  primitive.X_LG = ToIsometry(collision.origin);
  const bool capsule = collision.name.rfind("capsule", 0) == 0;
  switch (collision.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*collision.geometry);
      primitive.shape = ShapeType::kBox;
      primitive.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(*collision.geometry);
      primitive.shape = ShapeType::kSphere;
      primitive.size = Eigen::Vector3d(sphere.radius, 0, 0);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cylinder = static_cast<const urdf::Cylinder&>(*collision.geometry);
      primitive.shape = capsule ? ShapeType::kCapsule : ShapeType::kCylinder;
      primitive.size = Eigen::Vector3d(cylinder.radius, cylinder.length, 0);
      break;
    }
    default:
      NB_THROW_UNLESS(false, source << ": link '" << link_name
                                    << "': <collision> geometry: expected box, sphere, "
                                       "cylinder or capsule, got a mesh");
  }
  NB_THROW_UNLESS(
      primitive.size.allFinite() && primitive.size.maxCoeff() > 0 && primitive.size.minCoeff() >= 0,
      source << ": link '" << link_name << "': <collision> size: expected positive dimensions");
  return primitive;
}

}  // namespace

std::string_view ShapeTypeName(ShapeType shape) {
  switch (shape) {
    case ShapeType::kBox:
      return "box";
    case ShapeType::kSphere:
      return "sphere";
    case ShapeType::kCapsule:
      return "capsule";
    case ShapeType::kCylinder:
      return "cylinder";
  }
  return "?";
}

std::string_view TcpName(Tcp tcp) {
  switch (tcp) {
    case Tcp::kPalm:
      return "palm";
    case Tcp::kThumbTip:
      return "thumb_tip";
    case Tcp::kIndexTip:
      return "index_tip";
    case Tcp::kMiddleTip:
      return "middle_tip";
    case Tcp::kPinkyTip:
      return "pinky_tip";
  }
  return "?";
}

RobotModel RobotModel::Load(const std::filesystem::path& urdf_path) {
  return FromUrdfString(ReadInputFile(urdf_path, "a URDF file"), urdf_path.string());
}

RobotModel RobotModel::FromUrdfString(std::string_view xml, std::string source_name) {
  const std::string& source = source_name;
  const std::optional<std::size_t> bad_byte = FirstInvalidUtf8Byte(xml);
  NB_THROW_UNLESS(!bad_byte, source << ": malformed URDF: byte " << *bad_byte
                                    << " is not UTF-8 text (expected XML in UTF-8)");
  urdf::ModelInterfaceSharedPtr urdf_model;
  try {
    urdf_model = urdf::parseURDF(std::string(xml));
  } catch (const std::exception& e) {
    NB_THROW_UNLESS(false, source << ": malformed URDF: " << e.what());
  }
  NB_THROW_UNLESS(urdf_model != nullptr,
                  source << ": malformed URDF (urdfdom could not parse it; its message is "
                            "printed above)");
  NB_THROW_UNLESS(urdf_model->getRoot() != nullptr, source << ": URDF has no root link");

  RobotModel model;
  model.source_name_ = std::move(source_name);
  model.robot_name_ = urdf_model->getName();

  // Depth-first walk from the root gives a topological order of links and joints.
  std::vector<urdf::LinkConstSharedPtr> stack = {urdf_model->getRoot()};
  std::vector<int> stack_parent_joint = {-1};
  while (!stack.empty()) {
    urdf::LinkConstSharedPtr urdf_link = stack.back();
    const int parent_joint = stack_parent_joint.back();
    stack.pop_back();
    stack_parent_joint.pop_back();

    Link link;
    link.name = urdf_link->name;
    link.parent_joint = parent_joint;
    link.colour = ColourOf(*urdf_link);
    const bool is_root = parent_joint < 0;
    if (urdf_link->inertial) {
      const urdf::Inertial& in = *urdf_link->inertial;
      const Eigen::Isometry3d X_LI = ToIsometry(in.origin);
      Eigen::Matrix3d I;
      I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
      link.inertial.mass_kg = in.mass;
      link.inertial.p_LCm = X_LI.translation();
      link.inertial.I_Cm = X_LI.linear() * I * X_LI.linear().transpose();
    }
    if (!is_root) {
      NB_THROW_UNLESS(
          urdf_link->inertial != nullptr,
          model.source_name_ << ": link '" << link.name << "': <inertial>: expected one, got none");
      NB_THROW_UNLESS(std::isfinite(link.inertial.mass_kg) && link.inertial.mass_kg > 0,
                      model.source_name_ << ": link '" << link.name
                                         << "': <inertial><mass>: expected > 0, got "
                                         << link.inertial.mass_kg);
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(link.inertial.I_Cm);
      NB_THROW_UNLESS(link.inertial.I_Cm.allFinite() && eig.eigenvalues().minCoeff() > 0,
                      model.source_name_ << ": link '" << link.name
                                         << "': <inertial><inertia>: expected a positive "
                                            "definite tensor, got eigenvalues "
                                         << eig.eigenvalues().transpose());
    }
    for (const auto& collision : urdf_link->collision_array) {
      if (collision)
        link.collisions.push_back(ToPrimitive(*collision, model.source_name_, link.name));
    }
    const int link_index = static_cast<int>(model.links_.size());
    if (parent_joint >= 0) model.joints_[parent_joint].child_link = link_index;

    // Children in reverse so that the first child joint is visited first.
    for (auto it = urdf_link->child_joints.rbegin(); it != urdf_link->child_joints.rend(); ++it) {
      const urdf::Joint& uj = **it;
      Joint joint;
      joint.name = uj.name;
      joint.parent_link = link_index;
      joint.X_PJ = ToIsometry(uj.parent_to_joint_origin_transform);
      if (uj.type == urdf::Joint::REVOLUTE) {
        joint.type = JointType::kRevolute;
        Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
        NB_THROW_UNLESS(axis.norm() > 1e-9, model.source_name_ << ": joint '" << joint.name
                                                               << "': <axis>: expected a "
                                                                  "non-zero vector");
        joint.axis = axis.normalized();
        NB_THROW_UNLESS(uj.limits != nullptr, model.source_name_
                                                  << ": joint '" << joint.name
                                                  << "': <limit>: expected one for a "
                                                     "revolute joint, got none");
        joint.lower_rad = uj.limits->lower;
        joint.upper_rad = uj.limits->upper;
        joint.velocity_limit = uj.limits->velocity;
        joint.effort_limit = uj.limits->effort;
        NB_THROW_UNLESS(joint.lower_rad <= joint.upper_rad,
                        model.source_name_ << ": joint '" << joint.name
                                           << "': <limit>: expected lower <= upper, got "
                                           << joint.lower_rad << " > " << joint.upper_rad);
      } else if (uj.type == urdf::Joint::FIXED) {
        joint.type = JointType::kFixed;
      } else {
        NB_THROW_UNLESS(false, model.source_name_ << ": joint '" << joint.name
                                                  << "': type: expected revolute or fixed, "
                                                     "got an unsupported type ("
                                                  << uj.type << ")");
      }
      if (uj.mimic) {
        joint.mimic_joint = uj.mimic->joint_name;
        joint.mimic_multiplier = uj.mimic->multiplier;
        joint.mimic_offset = uj.mimic->offset;
      }
      model.joints_.push_back(std::move(joint));
      stack.push_back(urdf_model->getLink(uj.child_link_name));
      stack_parent_joint.push_back(static_cast<int>(model.joints_.size()) - 1);
    }
    model.links_.push_back(std::move(link));
  }
  for (int j = 0; j < model.num_joints(); ++j) {
    model.links_[model.joints_[j].parent_link].child_joints.push_back(j);
  }

  // The joints and links the controller needs.
  for (int i = 0; i < kNumArmJoints; ++i) {
    const int j = model.FindJoint(kArmJointNames[i]);
    NB_THROW_UNLESS(j >= 0, model.source_name_ << ": joint '" << kArmJointNames[i]
                                               << "': expected (the arm controller needs it), "
                                                  "got none");
    NB_THROW_UNLESS(
        model.joints_[j].type == JointType::kRevolute,
        model.source_name_ << ": joint '" << kArmJointNames[i] << "': type: expected revolute");
    model.joints_[j].arm_index = i;
    model.arm_joints_[i] = j;
    model.arm_lower_[i] = model.joints_[j].lower_rad;
    model.arm_upper_[i] = model.joints_[j].upper_rad;
  }
  for (int i = 0; i < kNumFingerJoints; ++i) {
    const int j = model.FindJoint(kFingerJointNames[i]);
    NB_THROW_UNLESS(j >= 0, model.source_name_ << ": joint '" << kFingerJointNames[i]
                                               << "': expected (the hand synergy controller "
                                                  "needs it), got none");
    NB_THROW_UNLESS(
        model.joints_[j].type == JointType::kRevolute,
        model.source_name_ << ": joint '" << kFingerJointNames[i] << "': type: expected revolute");
    model.joints_[j].finger_index = i;
    model.finger_joints_[i] = j;
    model.finger_lower_[i] = model.joints_[j].lower_rad;
    model.finger_upper_[i] = model.joints_[j].upper_rad;
  }
  // The arm chain must end in the palm: the palm is the child of r_wrist_x.
  model.palm_link_ = model.FindLink(kPalmLink);
  NB_THROW_UNLESS(model.palm_link_ >= 0,
                  model.source_name_ << ": link '" << kPalmLink << "': expected, got none");
  NB_THROW_UNLESS(
      model.joints_[model.arm_joints_[5]].child_link == model.palm_link_,
      model.source_name_ << ": joint 'r_wrist_x': child: expected '" << kPalmLink << "'");

  // Palm TCP: centre of the +y face of the palm's box; z = +y, x = -z, y = -x (link axes).
  {
    const Link& palm = model.links_[model.palm_link_];
    const CollisionPrimitive* box = nullptr;
    for (const auto& c : palm.collisions) {
      if (c.shape == ShapeType::kBox) {
        box = &c;
        break;
      }
    }
    NB_THROW_UNLESS(box != nullptr, model.source_name_ << ": link '" << kPalmLink
                                                       << "': <collision>: expected a box "
                                                          "(the palm), got none");
    TcpFrame& tcp = model.tcps_[static_cast<int>(Tcp::kPalm)];
    tcp.link = model.palm_link_;
    tcp.X_LT.translation() = box->X_LG * Eigen::Vector3d(0, box->size.y() / 2, 0);
    Eigen::Matrix3d R;
    R.col(0) = -Eigen::Vector3d::UnitZ();
    R.col(1) = -Eigen::Vector3d::UnitX();
    R.col(2) = Eigen::Vector3d::UnitY();
    tcp.X_LT.linear() = R;
  }
  for (int t = 0; t < 4; ++t) {
    const int l = model.FindLink(kTipLinks[t]);
    NB_THROW_UNLESS(l >= 0, model.source_name_ << ": link '" << kTipLinks[t]
                                               << "': expected (a finger tip TCP), got none");
    NB_THROW_UNLESS(!model.links_[l].collisions.empty(),
                    model.source_name_ << ": link '" << kTipLinks[t]
                                       << "': <collision>: expected the distal segment, got "
                                          "none");
    TcpFrame& tcp = model.tcps_[t + 1];
    tcp.link = l;
    tcp.X_LT.translation() = 2.0 * model.links_[l].collisions.front().X_LG.translation();
  }
  return model;
}

int RobotModel::FindLink(std::string_view name) const {
  for (int i = 0; i < num_links(); ++i) {
    if (links_[i].name == name) return i;
  }
  return -1;
}

int RobotModel::FindJoint(std::string_view name) const {
  for (int i = 0; i < num_joints(); ++i) {
    if (joints_[i].name == name) return i;
  }
  return -1;
}

int RobotModel::LinkIndex(std::string_view name) const {
  const int i = FindLink(name);
  NB_THROW_UNLESS(i >= 0, source_name_ << ": link '" << name << "': expected, got none");
  return i;
}

int RobotModel::JointIndex(std::string_view name) const {
  const int i = FindJoint(name);
  NB_THROW_UNLESS(i >= 0, source_name_ << ": joint '" << name << "': expected, got none");
  return i;
}

double RobotModel::moving_mass_kg() const {
  double mass = 0;
  for (int i = 1; i < num_links(); ++i) mass += links_[i].inertial.mass_kg;
  return mass;
}

std::filesystem::path DefaultUrdfPath() {
  return std::filesystem::path(NICOBENCH_SOURCE_DIR) / "sim/model/models/nico_right_arm.urdf";
}

const RobotModel& DefaultRobotModel() {
  static const RobotModel model = RobotModel::Load(DefaultUrdfPath());
  return model;
}

}  // namespace nicobench::sim
