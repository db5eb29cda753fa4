#include "sim/world/world.h"

#include <ode/ode.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <sstream>

#include "core/common/check.h"
#include "sim/model/kinematics.h"
#include "sim/world/fault_detector.h"
#include "sim/world/grasp_assist.h"
#include "sim/world/gravity_compensation.h"
#include "sim/world/joint_servo.h"

namespace nicobench::sim {
namespace {

static_assert(sizeof(dReal) == sizeof(double), "nicobench needs ODE in double precision");

void EnsureOdeForThisThread() {
  static std::once_flag init;
  std::call_once(init, [] { dInitODE2(0); });
  thread_local bool allocated = false;
  if (!allocated) {
    dAllocateODEDataForThread(dAllocateMaskAll);
    allocated = true;
  }
}

void SetBodyPose(dBodyID body, const Eigen::Isometry3d& X) {
  dBodySetPosition(body, X.translation().x(), X.translation().y(), X.translation().z());
  const Eigen::Quaterniond q(X.linear());
  const dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(body, dq);
}

Eigen::Isometry3d BodyPose(dBodyID body) {
  const dReal* p = dBodyGetPosition(body);
  const dReal* q = dBodyGetQuaternion(body);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

void ToOdeMatrix(const Eigen::Matrix3d& R, dMatrix3 out) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out[i * 4 + j] = R(i, j);
    out[i * 4 + 3] = 0;
  }
}

dGeomID CreateGeom(dSpaceID space, const CollisionPrimitive& c) {
  switch (c.shape) {
    case ShapeType::kBox:
      return dCreateBox(space, c.size.x(), c.size.y(), c.size.z());
    case ShapeType::kSphere:
      return dCreateSphere(space, c.size.x());
    case ShapeType::kCapsule:
      return dCreateCapsule(space, c.size.x(), c.size.y());
    case ShapeType::kCylinder:
      return dCreateCylinder(space, c.size.x(), c.size.y());
  }
  return nullptr;
}

// Places a geom on a body at X_BG (body frame = centre-of-mass frame), or in the world
// at X_WG for a static geom.
void PlaceGeom(dGeomID geom, dBodyID body, const Eigen::Isometry3d& X) {
  dMatrix3 R;
  ToOdeMatrix(X.linear(), R);
  if (body != nullptr) {
    dGeomSetBody(geom, body);
    dGeomSetOffsetPosition(geom, X.translation().x(), X.translation().y(), X.translation().z());
    dGeomSetOffsetRotation(geom, R);
  } else {
    dGeomSetPosition(geom, X.translation().x(), X.translation().y(), X.translation().z());
    dGeomSetRotation(geom, R);
  }
}

// The table is two geoms: a box the robot collides with, and its top plane (infinite)
// that objects rest on, because ODE's cylinder-box collider lets upright cylinders
// topple on a box while cylinder-plane contacts are stable.
enum class GeomKind { kRobot, kTable, kTablePlane, kFloor, kObject };

struct GeomTag {
  GeomKind kind = GeomKind::kRobot;
  int link = -1;       // robot link index
  int hand_part = -1;  // HandPart, or -1 for non-hand links
  double friction = 1.0;
};

constexpr double kRadToDeg = 180.0 / M_PI;
constexpr double kStopMarginRad = 0.05;

}  // namespace

struct World::Impl {
  const RobotModel& model;
  WorldOptions options;

  dWorldID world = nullptr;
  dSpaceID robot_space = nullptr;
  dSpaceID env_space = nullptr;
  dJointGroupID contact_group = nullptr;
  dThreadingImplementationID threading = nullptr;

  std::vector<dBodyID> bodies;   // per link; nullptr for the root
  std::vector<dJointID> joints;  // per model joint
  std::vector<Eigen::Vector3d> p_LCm;
  std::deque<GeomTag> tags;  // stable addresses for dGeomSetData
  std::vector<int> hand_part_of_link;

  dBodyID object_body = nullptr;
  std::vector<dGeomID> object_geoms;
  const ObjectSpec* object = nullptr;
  GeomTag object_tag;

  // The parts the step calls.
  std::vector<JointServo> arm_servos;     // controller order
  std::vector<JointServo> finger_servos;  // controller order
  GravityCompensation gravity_compensation;
  GraspAssist grasp_assist;
  FaultDetector fault_detector;

  ArmVector arm_target = ArmVector::Zero();
  ArmVector arm_ff = ArmVector::Zero();
  FingerVector finger_target = FingerVector::Zero();
  double time = 0;
  std::int64_t steps = 0;
  HandContacts contacts;
  bool object_on_table = false;
  std::vector<dContact> contact_buffer;

  Impl(const RobotModel& m, const WorldOptions& o)
      : model(m),
        options(o),
        gravity_compensation(m, o.gravity_z),
        grasp_assist(GraspAssistOptions{o.grasp_engage_closure_deg, o.grasp_release_fraction}),
        fault_detector(m, FaultDetectorOptions{o.fault_max_speed, o.fault_limit_margin_rad}) {}

  static void NearCallback(void* data, dGeomID g1, dGeomID g2) {
    static_cast<Impl*>(data)->Collide(g1, g2);
  }

  void Collide(dGeomID g1, dGeomID g2) {
    dBodyID b1 = dGeomGetBody(g1), b2 = dGeomGetBody(g2);
    if (b1 == nullptr && b2 == nullptr) return;
    const auto* t1 = static_cast<const GeomTag*>(dGeomGetData(g1));
    const auto* t2 = static_cast<const GeomTag*>(dGeomGetData(g2));
    // Static robot geoms (the torso) only stop the object.
    if ((t1->kind == GeomKind::kRobot && b1 == nullptr && t2->kind != GeomKind::kObject) ||
        (t2->kind == GeomKind::kRobot && b2 == nullptr && t1->kind != GeomKind::kObject)) {
      return;
    }
    const int n =
        dCollide(g1, g2, options.max_contacts_per_pair, &contact_buffer[0].geom, sizeof(dContact));
    if (n == 0) return;
    const GeomTag* robot =
        t1->kind == GeomKind::kRobot ? t1 : (t2->kind == GeomKind::kRobot ? t2 : nullptr);
    const bool with_object = t1->kind == GeomKind::kObject || t2->kind == GeomKind::kObject;
    const bool hand_object = robot != nullptr && with_object && robot->hand_part >= 0;
    if (hand_object) {
      contacts.part[robot->hand_part] = true;
      contacts.num_contacts += n;
      if (grasp_assist.attached()) return;  // the attachment holds the object
    }
    if (with_object && (t1->kind == GeomKind::kTablePlane || t2->kind == GeomKind::kTablePlane)) {
      object_on_table = true;
    }
    const double mu = std::min(t1->friction, t2->friction);
    for (int i = 0; i < n; ++i) {
      dContact& c = contact_buffer[i];
      c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      c.surface.mu = mu;
      c.surface.soft_erp = options.contact_erp;
      c.surface.soft_cfm = options.contact_cfm;
      dJointID j = dJointCreateContact(world, contact_group, &c);
      dJointAttach(j, b1, b2);
    }
  }

  double CommandedClosureDeg() const {
    return std::max(finger_target[4], finger_target[7]) * kRadToDeg;
  }

  void ApplyMotors() {
    if (options.gravity_compensation) {
      gravity_compensation.Apply(bodies, joints, grasp_assist.attached() ? object_body : nullptr,
                                 object != nullptr ? object->mass_kg : 0.0);
    }
    for (int i = 0; i < kNumArmJoints; ++i) {
      const dJointID j = joints[model.arm_joints()[i]];
      const MotorCommand c = arm_servos[i].Command(arm_target[i], dJointGetHingeAngle(j), arm_ff[i]);
      dJointSetHingeParam(j, dParamVel, c.velocity);
    }
    for (int i = 0; i < kNumFingerJoints; ++i) {
      const dJointID j = joints[model.finger_joints()[i]];
      const MotorCommand c = finger_servos[i].Command(finger_target[i], dJointGetHingeAngle(j), 0.0);
      dJointSetHingeParam(j, dParamVel, c.velocity);
    }
  }
};

World::World(const RobotModel& model, const WorldOptions& options)
    : impl_(std::make_unique<Impl>(model, options)) {
  const double steps_per_frame = (1.0 / 60.0) / options.step_size_s;
  NB_THROW_UNLESS(
      options.step_size_s > 0 && std::abs(steps_per_frame - std::round(steps_per_frame)) < 1e-9,
      "WorldOptions.step_size_s: expected 1/(60 k) s for an integer k, got "
          << options.step_size_s);
  NB_THROW_UNLESS(
      options.quickstep_iterations > 0,
      "WorldOptions.quickstep_iterations: expected > 0, got " << options.quickstep_iterations);
  NB_THROW_UNLESS(
      options.max_contacts_per_pair > 0 && options.max_contacts_per_pair <= 64,
      "WorldOptions.max_contacts_per_pair: expected 1..64, got " << options.max_contacts_per_pair);
  EnsureOdeForThisThread();
  Impl& d = *impl_;
  d.contact_buffer.resize(options.max_contacts_per_pair);
  for (int i = 0; i < kNumArmJoints; ++i) {
    const Joint& joint = model.joints()[model.arm_joints()[i]];
    d.arm_servos.push_back(options.servo ? JointServo::Dynamixel(NicoArmServos()[i])
                                         : JointServo::Ideal(options.arm_kp[i], joint.velocity_limit,
                                                             options.arm_max_torque[i]));
  }
  for (int i = 0; i < kNumFingerJoints; ++i) {
    const Joint& joint = model.joints()[model.finger_joints()[i]];
    d.finger_servos.push_back(
        JointServo::Ideal(options.finger_kp, joint.velocity_limit, options.finger_max_torque));
  }

  d.world = dWorldCreate();
  dWorldSetGravity(d.world, 0, 0, options.gravity_z);
  dWorldSetERP(d.world, options.erp);
  dWorldSetCFM(d.world, options.cfm);
  dWorldSetQuickStepNumIterations(d.world, options.quickstep_iterations);
  dWorldSetQuickStepW(d.world, options.quickstep_sor);
  dWorldSetContactSurfaceLayer(d.world, 0.0005);
  dWorldSetContactMaxCorrectingVel(d.world, 1.0);
  dWorldSetAutoDisableFlag(d.world, 0);
  d.threading = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(d.world, dThreadingImplementationGetFunctions(d.threading),
                                       d.threading);
  d.robot_space = dSimpleSpaceCreate(nullptr);
  d.env_space = dSimpleSpaceCreate(nullptr);
  d.contact_group = dJointGroupCreate(0);

  // Which hand part each link belongs to (palm, or the finger whose chain it is on).
  d.hand_part_of_link.assign(model.num_links(), -1);
  d.hand_part_of_link[model.palm_link()] = static_cast<int>(HandPart::kPalm);
  // The wrist link (between wrist_z and wrist_x) is the hand's base: a flat-hand push of
  // a large object leads with it, and that touch is a touch of the hand.
  d.hand_part_of_link[model.joints()[model.arm_joints()[kNumArmJoints - 1]].parent_link] =
      static_cast<int>(HandPart::kWrist);
  for (int i = 0; i < kNumFingerJoints; ++i) {
    const std::string_view name = kFingerJointNames[i];
    HandPart part = HandPart::kThumb;
    if (name.starts_with("r_index")) part = HandPart::kIndex;
    if (name.starts_with("r_middle")) part = HandPart::kMiddle;
    if (name.starts_with("r_pinky")) part = HandPart::kPinky;
    d.hand_part_of_link[model.joints()[model.finger_joints()[i]].child_link] =
        static_cast<int>(part);
  }

  // Bodies at q = 0 (ODE measures hinge angles from the pose at creation).
  const std::vector<Eigen::Isometry3d> X_WL =
      LinkPoses(model, ArmVector::Zero(), FingerVector::Zero());
  d.bodies.assign(model.num_links(), nullptr);
  d.p_LCm.assign(model.num_links(), Eigen::Vector3d::Zero());
  for (int l = 0; l < model.num_links(); ++l) {
    const Link& link = model.links()[l];
    dBodyID body = nullptr;
    if (l > 0) {
      body = dBodyCreate(d.world);
      d.p_LCm[l] = link.inertial.p_LCm;
      // Armature: reflected rotor inertia added to every link, which keeps the gram-scale
      // finger links well conditioned in QuickStep.
      const double armature = link.colour == ColourGroup::kHand ? options.hand_armature_inertia
                                                                : options.armature_inertia;
      const Eigen::Matrix3d I = link.inertial.I_Cm + armature * Eigen::Matrix3d::Identity();
      dMass mass;
      dMassSetParameters(&mass, link.inertial.mass_kg, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1),
                         I(0, 2), I(1, 2));
      dBodySetMass(body, &mass);
      Eigen::Isometry3d X_WB = X_WL[l];
      X_WB.translate(d.p_LCm[l]);
      SetBodyPose(body, X_WB);
      d.bodies[l] = body;
    }
    const Scenario& scenario = DefaultScenario();
    const double friction =
        link.colour == ColourGroup::kHand ? scenario.hand_friction : scenario.arm_friction;
    for (const CollisionPrimitive& c : link.collisions) {
      dGeomID geom = CreateGeom(d.robot_space, c);
      d.tags.push_back(GeomTag{GeomKind::kRobot, l, d.hand_part_of_link[l], friction});
      dGeomSetData(geom, &d.tags.back());
      if (body != nullptr) {
        PlaceGeom(geom, body, Eigen::Translation3d(-d.p_LCm[l]) * c.X_LG);
      } else {
        PlaceGeom(geom, nullptr, X_WL[l] * c.X_LG);
      }
    }
  }
  d.joints.assign(model.num_joints(), nullptr);
  for (int j = 0; j < model.num_joints(); ++j) {
    const Joint& joint = model.joints()[j];
    dBodyID child = d.bodies[joint.child_link];
    dBodyID parent = d.bodies[joint.parent_link];
    if (joint.type == JointType::kFixed) {
      d.joints[j] = dJointCreateFixed(d.world, nullptr);
      dJointAttach(d.joints[j], child, parent);
      dJointSetFixed(d.joints[j]);
      continue;
    }
    dJointID h = dJointCreateHinge(d.world, nullptr);
    dJointAttach(h, child, parent);
    const Eigen::Vector3d anchor = X_WL[joint.child_link].translation();
    const Eigen::Vector3d axis = X_WL[joint.child_link].linear() * joint.axis;
    dJointSetHingeAnchor(h, anchor.x(), anchor.y(), anchor.z());
    dJointSetHingeAxis(h, axis.x(), axis.y(), axis.z());
    // The stops sit a little outside the URDF limits: targets are clamped to the limits,
    // so a joint resting at a limit (an open finger at 0) is held by its motor instead of
    // by a stop row fighting the motor row, which QuickStep resolves badly for the
    // gram-scale finger links.
    dJointSetHingeParam(h, dParamLoStop, std::max(-M_PI, joint.lower_rad - kStopMarginRad));
    dJointSetHingeParam(h, dParamHiStop, std::min(M_PI, joint.upper_rad + kStopMarginRad));
    const JointServo& servo = joint.arm_index >= 0 ? d.arm_servos[joint.arm_index]
                                                   : d.finger_servos[joint.finger_index];
    dJointSetHingeParam(h, dParamFMax, servo.max_torque());
    // A Dynamixel's motor is a damper towards its no-load speed (joint_servo.h); the ideal
    // servo keeps ODE's stiff default.
    if (servo.motor_cfm() >= 0) dJointSetHingeParam(h, dParamCFM, servo.motor_cfm());
    dJointSetHingeParam(h, dParamVel, 0);
    d.joints[j] = h;
  }

  // Environment: table and floor.
  const TableSpec& table = Table();
  dGeomID table_geom = dCreateBox(d.env_space, table.size.x(), table.size.y(), table.size.z());
  dGeomSetPosition(table_geom, table.centre_W.x(), table.centre_W.y(), table.centre_W.z());
  d.tags.push_back(GeomTag{GeomKind::kTable, -1, -1, table.friction});
  dGeomSetData(table_geom, &d.tags.back());
  dGeomID table_top = dCreatePlane(d.env_space, 0, 0, 1, table.top_height_m);
  d.tags.push_back(GeomTag{GeomKind::kTablePlane, -1, -1, table.friction});
  dGeomSetData(table_top, &d.tags.back());
  dGeomID floor = dCreatePlane(d.env_space, 0, 0, 1, 0);
  d.tags.push_back(GeomTag{GeomKind::kFloor, -1, -1, DefaultScenario().floor_friction});
  dGeomSetData(floor, &d.tags.back());

  Reset(ArmVector::Zero(), FingerVector::Zero());
}

World::~World() {
  if (!impl_) return;
  EnsureOdeForThisThread();
  Impl& d = *impl_;
  RemoveObject();
  dJointGroupDestroy(d.contact_group);
  dSpaceDestroy(d.robot_space);  // destroys its geoms
  dSpaceDestroy(d.env_space);
  dWorldDestroy(d.world);  // destroys bodies and joints
  dThreadingFreeImplementation(d.threading);
}

void World::Reset(const ArmVector& q_arm_in, const FingerVector& q_finger_in) {
  EnsureOdeForThisThread();
  Impl& d = *impl_;
  const RobotModel& model = d.model;
  const ArmVector q_arm = q_arm_in.cwiseMax(model.arm_lower()).cwiseMin(model.arm_upper());
  const FingerVector q_finger =
      q_finger_in.cwiseMax(model.finger_lower()).cwiseMin(model.finger_upper());
  RemoveObject();
  const std::vector<Eigen::Isometry3d> X_WL = LinkPoses(model, q_arm, q_finger);
  for (int l = 1; l < model.num_links(); ++l) {
    Eigen::Isometry3d X_WB = X_WL[l];
    X_WB.translate(d.p_LCm[l]);
    SetBodyPose(d.bodies[l], X_WB);
    dBodySetLinearVel(d.bodies[l], 0, 0, 0);
    dBodySetAngularVel(d.bodies[l], 0, 0, 0);
  }
  d.arm_target = q_arm;
  d.arm_ff.setZero();
  d.finger_target = q_finger;
  d.time = 0;
  d.steps = 0;
  d.contacts = HandContacts{};
  d.object_on_table = false;
  d.fault_detector.Clear();
  dJointGroupEmpty(d.contact_group);
}

void World::PlaceObject(const ObjectSpec& spec, const Eigen::Isometry3d& X_WO) {
  EnsureOdeForThisThread();
  Impl& d = *impl_;
  RemoveObject();
  NB_THROW_UNLESS(!spec.primitives.empty() && spec.mass_kg > 0,
                  "object '" << spec.name << "': expected primitives and a positive mass");
  d.object = &spec;
  d.object_body = dBodyCreate(d.world);
  dMass mass;
  const Eigen::Matrix3d& I = spec.inertia;
  dMassSetParameters(&mass, spec.mass_kg, 0, 0, 0, I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2),
                     I(1, 2));
  dBodySetMass(d.object_body, &mass);
  SetBodyPose(d.object_body, X_WO);
  d.object_tag = GeomTag{GeomKind::kObject, -1, -1, spec.friction};
  for (const CollisionPrimitive& c : spec.primitives) {
    dGeomID geom = CreateGeom(d.env_space, c);
    dGeomSetData(geom, &d.object_tag);
    PlaceGeom(geom, d.object_body, c.X_LG);
    d.object_geoms.push_back(geom);
  }
}

void World::RemoveObject() {
  Impl& d = *impl_;
  d.grasp_assist.Release();
  for (dGeomID g : d.object_geoms) dGeomDestroy(g);
  d.object_geoms.clear();
  if (d.object_body != nullptr) {
    dJointGroupEmpty(d.contact_group);  // contacts may reference the body
    dBodyDestroy(d.object_body);
  }
  d.object_body = nullptr;
  d.object = nullptr;
}

bool World::has_object() const { return impl_->object_body != nullptr; }
const ObjectSpec* World::object_spec() const { return impl_->object; }

void World::SetArmTargets(const ArmVector& q, const ArmVector& dq_ff) {
  const RobotModel& model = impl_->model;
  impl_->arm_target = q.cwiseMax(model.arm_lower()).cwiseMin(model.arm_upper());
  // No feed-forward into a limit: a clamped target does not move.
  impl_->arm_ff = (impl_->arm_target.array() == q.array()).select(dq_ff, 0.0);
}

void World::SetFingerTargets(const FingerVector& q) {
  const RobotModel& model = impl_->model;
  impl_->finger_target = q.cwiseMax(model.finger_lower()).cwiseMin(model.finger_upper());
}

const ArmVector& World::arm_targets() const { return impl_->arm_target; }
const FingerVector& World::finger_targets() const { return impl_->finger_target; }

void World::Step() {
  Impl& d = *impl_;
  if (d.fault_detector.fault().faulted) return;
  EnsureOdeForThisThread();
  d.ApplyMotors();
  dJointGroupEmpty(d.contact_group);
  d.contacts = HandContacts{};
  d.object_on_table = false;
  // Robot against environment (table, floor, object), then object against table/floor;
  // robot links never collide with each other.
  dSpaceCollide2(reinterpret_cast<dGeomID>(d.robot_space), reinterpret_cast<dGeomID>(d.env_space),
                 &d, &Impl::NearCallback);
  if (d.object_body != nullptr) dSpaceCollide(d.env_space, &d, &Impl::NearCallback);
  if (d.options.grasp_assist) {
    d.grasp_assist.Update(d.world, d.contacts, d.CommandedClosureDeg(), d.object_body,
                          d.bodies[d.model.palm_link()]);
  }
  dWorldQuickStep(d.world, d.options.step_size_s);
  d.time += d.options.step_size_s;
  ++d.steps;
  d.fault_detector.Check(d.time, d.bodies, d.joints, d.object_body,
                         d.object != nullptr ? d.object->name : std::string());
}

void World::Step(int n) {
  for (int i = 0; i < n && !impl_->fault_detector.fault().faulted; ++i) Step();
}

double World::step_size() const { return impl_->options.step_size_s; }
double World::time() const { return impl_->time; }
std::int64_t World::step_count() const { return impl_->steps; }

ArmVector World::arm_q() const {
  ArmVector q;
  for (int i = 0; i < kNumArmJoints; ++i) {
    q[i] = dJointGetHingeAngle(impl_->joints[impl_->model.arm_joints()[i]]);
  }
  return q;
}

ArmVector World::arm_dq() const {
  ArmVector q;
  for (int i = 0; i < kNumArmJoints; ++i) {
    q[i] = dJointGetHingeAngleRate(impl_->joints[impl_->model.arm_joints()[i]]);
  }
  return q;
}

FingerVector World::finger_q() const {
  FingerVector q;
  for (int i = 0; i < kNumFingerJoints; ++i) {
    q[i] = dJointGetHingeAngle(impl_->joints[impl_->model.finger_joints()[i]]);
  }
  return q;
}

FingerVector World::finger_dq() const {
  FingerVector q;
  for (int i = 0; i < kNumFingerJoints; ++i) {
    q[i] = dJointGetHingeAngleRate(impl_->joints[impl_->model.finger_joints()[i]]);
  }
  return q;
}

Eigen::Isometry3d World::LinkPose(int link) const {
  NB_DEMAND(link >= 0 && link < impl_->model.num_links());
  if (impl_->bodies[link] == nullptr) return Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X = BodyPose(impl_->bodies[link]);
  X.translate(-impl_->p_LCm[link]);
  return X;
}

namespace {
FrameVelocity PointVelocity(dBodyID body, const Eigen::Vector3d& p_W) {
  FrameVelocity v;
  if (body == nullptr) return v;
  dVector3 out;
  dBodyGetPointVel(body, p_W.x(), p_W.y(), p_W.z(), out);
  v.linear = Eigen::Vector3d(out[0], out[1], out[2]);
  const dReal* w = dBodyGetAngularVel(body);
  v.angular = Eigen::Vector3d(w[0], w[1], w[2]);
  return v;
}
}  // namespace

FrameVelocity World::LinkVelocity(int link) const {
  return PointVelocity(impl_->bodies[link], LinkPose(link).translation());
}

Eigen::Isometry3d World::TcpPose(Tcp tcp) const {
  const TcpFrame& frame = impl_->model.tcp(tcp);
  return LinkPose(frame.link) * frame.X_LT;
}

FrameVelocity World::TcpVelocity(Tcp tcp) const {
  const TcpFrame& frame = impl_->model.tcp(tcp);
  return PointVelocity(impl_->bodies[frame.link], TcpPose(tcp).translation());
}

Eigen::Isometry3d World::ObjectPose() const {
  NB_DEMAND(impl_->object_body != nullptr);
  return BodyPose(impl_->object_body);
}

FrameVelocity World::ObjectVelocity() const {
  NB_DEMAND(impl_->object_body != nullptr);
  FrameVelocity v;
  const dReal* l = dBodyGetLinearVel(impl_->object_body);
  const dReal* w = dBodyGetAngularVel(impl_->object_body);
  v.linear = Eigen::Vector3d(l[0], l[1], l[2]);
  v.angular = Eigen::Vector3d(w[0], w[1], w[2]);
  return v;
}

const HandContacts& World::HandObjectContacts() const { return impl_->contacts; }
bool World::ObjectTouchesTable() const { return impl_->object_on_table; }
bool World::grasp_attached() const { return impl_->grasp_assist.attached(); }
const WorldFault& World::fault() const { return impl_->fault_detector.fault(); }
const RobotModel& World::model() const { return impl_->model; }
const WorldOptions& World::options() const { return impl_->options; }

void World::SeedOdeRandom(std::uint64_t seed) { dRandSetSeed(static_cast<unsigned long>(seed)); }

}  // namespace nicobench::sim
