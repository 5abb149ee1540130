// pick_place_hand's environment: the scene (table, plate, one bottle with seeded mass and friction,
// the UR5 + 16-joint hand with 11 pads and a wrist camera on the palm), action execution through
// the end-effector plugin (decode + IK -> joint targets, via detail::ArmRig), observations and
// success (docs/sim.md, "pick_place_hand").
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "bench_arm.hpp"
#include "bench_geometry.hpp"
#include "vtla/bench_hand.hpp"
#include "vtla/core/error.hpp"
#include "vtla/sim.hpp"

namespace vtla::bench {

namespace {

using detail::palm_facing;
using detail::uniform;

// The hand's open pose: fingers straight, thumb swung in front of the palm below the fingers'
// reach (thumb_joint_0 near its upper limit), so a bottle slides between palm and fingers.
constexpr double kThumbSwing = 1.35;

// Pad names per finger (tip, proximal) in finger_forces() order.
const char* const kFingerPads[PickPlaceHandEnv::kFingers][2] = {
    {"index_tip_pad", "index_proximal_pad"},
    {"middle_tip_pad", "middle_proximal_pad"},
    {"ring_tip_pad", "ring_proximal_pad"},
    {"thumb_tip_pad", "thumb_proximal_pad"},
};
const char* const kPalmPads[3] = {"palm_upper_pad", "palm_mid_pad", "palm_lower_pad"};

}  // namespace

struct PickPlaceHandEnv::Impl {
  detail::ArmRig arm;
  const ObjectSpec* object = nullptr;
  int object_body = -1;
  double mass = 0, friction = 0;
  Eigen::VectorXd home_q, open_q;
  // Indices into the rig's pads.
  std::array<std::array<int, 2>, kFingers> finger_pad{};
  std::array<int, 3> palm_pad{};
  // Forward kinematics of the fingertips in the hand frame, for the hand's opening.
  KinematicChain index_tip, thumb_tip;
  std::vector<int> index_q, thumb_q;  // their joints' positions in effector_q

  Impl(const TaskConfig& task, std::shared_ptr<const EndEffector> eef, bool render) : arm(task, std::move(eef), render) {}
  const TaskConfig& task() const { return arm.task(); }

  std::string build_xml(const ObjectSpec& o, const Eigen::Vector3d& pos, double yaw) const {
    const TaskConfig& task = this->task();
    sim::SceneBuilder b(task.name);
    arm.add_tabletop(b);
    arm.add_plate(b);
    detail::add_rigid_object(b, o, pos, yaw, mass, friction);
    // The wrist camera sits on the palm's heel, in front of the palm, looking along the palm
    // normal (hand +x) with the index side (hand +y) up.
    return arm.finish_scene(b, "", "hand_base_link", "pos=\"0.035 0 -0.01\" xyaxes=\"0 0 1 0 1 0\" fovy=\"75\"");
  }

  double pad_force(int pad) const { return arm.rig().pads()[static_cast<size_t>(pad)].total(arm.scene()).fz; }
};

PickPlaceHandEnv::PickPlaceHandEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render)
    : impl_(std::make_unique<Impl>(task, std::move(effector), render)) {
  Impl& I = *impl_;
  const EndEffector& eef = I.arm.effector();
  const std::vector<std::string> joints = eef.effector_joint_names();
  if (eef.action_space().dim != 25 || joints.size() != 16)
    throw Error(task.source, task.name + " needs the 25-D dexterous-hand action space (16 hand joints); the effector has " +
                                 std::to_string(eef.action_space().dim));
  for (const ObjectSpec& o : task.objects)
    if (o.shape != "box" && o.shape != "cylinder")
      throw Error(o.node.loc().str(), "object '" + o.name + "': shape must be box or cylinder, got '" + o.shape + "'");
  // The layout's pads the grasp logic reads, by name.
  auto pad_index = [&](const std::string& name) {
    const int i = I.arm.layout().pad_index(name);
    if (i < 0) throw Error(task.layout, "the hand task needs a pad named '" + name + "'");
    return i;
  };
  for (int f = 0; f < kFingers; ++f)
    for (int k = 0; k < 2; ++k) I.finger_pad[static_cast<size_t>(f)][static_cast<size_t>(k)] = pad_index(kFingerPads[f][k]);
  for (int k = 0; k < 3; ++k) I.palm_pad[static_cast<size_t>(k)] = pad_index(kPalmPads[k]);
  // Fingertip kinematics for gripper_width().
  auto joint_slots = [&](const KinematicChain& c) {
    std::vector<int> slots;
    for (const std::string& j : c.joint_names()) {
      const auto it = std::find(joints.begin(), joints.end(), j);
      if (it == joints.end()) throw Error(task.urdf, "fingertip chain joint '" + j + "' is not a hand joint");
      slots.push_back(static_cast<int>(it - joints.begin()));
    }
    return slots;
  };
  I.index_tip = eef.model().chain("index_tip", "hand_base_link");
  I.thumb_tip = eef.model().chain("thumb_tip", "hand_base_link");
  I.index_q = joint_slots(I.index_tip);
  I.thumb_q = joint_slots(I.thumb_tip);
  // The open hand: every joint at 0 clamped to its limits, the thumb swung in front of the palm.
  I.open_q = Eigen::VectorXd::Zero(16);
  for (size_t i = 0; i < joints.size(); ++i) {
    const JointInfo& j = eef.model().joint(joints[i]);
    double q = joints[i] == "thumb_joint_0" ? kThumbSwing : 0.0;
    if (j.has_limits) q = std::clamp(q, j.lower, j.upper);
    I.open_q[static_cast<Eigen::Index>(i)] = q;
  }
  // The home pose: palm centre 25 cm above the table in front of the robot, palm facing away
  // from the robot (+x), index side up.
  Eigen::Isometry3d home = Eigen::Isometry3d::Identity();
  home.linear() = palm_facing(0.0);
  home.translation() = Eigen::Vector3d(0.30, 0.0, 0.25);
  I.home_q = I.arm.solve_home(home);
}

PickPlaceHandEnv::~PickPlaceHandEnv() = default;

Eigen::VectorXd PickPlaceHandEnv::open_hand() const { return impl_->open_q; }

void PickPlaceHandEnv::reset(const std::string& object, uint64_t seed, int cell) {
  Impl& I = *impl_;
  const TaskConfig& task = I.task();
  I.object = &task.object(object);
  std::mt19937_64 rng(seed);
  I.mass = uniform(rng, I.object->mass[0], I.object->mass[1]);
  I.friction = uniform(rng, I.object->friction[0], I.object->friction[1]);
  const std::array<double, 2> xy = task.grid_xy(cell);
  const Eigen::Vector3d pos(xy[0], xy[1], I.object->size[2] / 2 + 1e-4);
  const double yaw = uniform(rng, -task.yaw_jitter, task.yaw_jitter);
  I.arm.load(I.build_xml(*I.object, pos, yaw));
  I.object_body = I.arm.scene().body("object");
  // The hand's links touch each other at the knuckles and the thumb's base: the robot's geoms
  // collide with the world (table, plate, object) but not with one another.
  mjModel* m = I.arm.scene().model();
  for (int g = 0; g < m->ngeom; ++g)
    if (I.arm.is_robot_body(m->geom_bodyid[g])) {
      m->geom_contype[g] = 2;
      m->geom_conaffinity[g] = 1;
    }
  // Let the object settle with the arm held at home, the hand open.
  I.arm.home(I.home_q, I.open_q, 2 * task.substeps);
}

TaskObservation PickPlaceHandEnv::observe() { return impl_->arm.observe(prompt()); }

void PickPlaceHandEnv::step(const Eigen::VectorXd& action) {
  Impl& I = *impl_;
  I.arm.execute(action);
  if (I.arm.failure.empty() && object_on_plate() && !object_touches_hand()) I.arm.latch_success();
}

bool PickPlaceHandEnv::done() const { return impl_->arm.done(); }
bool PickPlaceHandEnv::success() const { return impl_->arm.success; }
int PickPlaceHandEnv::steps() const { return impl_->arm.steps; }
int PickPlaceHandEnv::success_step() const { return impl_->arm.success_step; }
const std::string& PickPlaceHandEnv::failure() const { return impl_->arm.failure; }
std::string PickPlaceHandEnv::prompt() const { return "pick up the " + impl_->object->label + " and move it to the plate"; }
const std::string& PickPlaceHandEnv::object_name() const { return impl_->object->name; }
RobotState PickPlaceHandEnv::robot_state() const { return impl_->arm.state(); }
Eigen::Isometry3d PickPlaceHandEnv::tcp_pose() const { return impl_->arm.tcp_pose(); }
std::vector<uint8_t> PickPlaceHandEnv::render(const std::string& camera) { return impl_->arm.render(camera); }
const ObjectSpec& PickPlaceHandEnv::object() const { return *impl_->object; }
double PickPlaceHandEnv::object_mass() const { return impl_->mass; }
double PickPlaceHandEnv::object_friction() const { return impl_->friction; }
std::array<double, 2> PickPlaceHandEnv::plate_xy() const { return impl_->task().plate_xy; }
double PickPlaceHandEnv::plate_top() const { return 2 * detail::kPlateHalfHeight; }
const TaskConfig& PickPlaceHandEnv::task() const { return impl_->task(); }
const EndEffector& PickPlaceHandEnv::effector() const { return impl_->arm.effector(); }

double PickPlaceHandEnv::gripper_width() const {
  const Impl& I = *impl_;
  const Eigen::VectorXd q = I.arm.state().effector_q;
  auto tip = [&](const KinematicChain& c, const std::vector<int>& slots) {
    Eigen::VectorXd qc(static_cast<Eigen::Index>(slots.size()));
    for (size_t i = 0; i < slots.size(); ++i) qc[static_cast<Eigen::Index>(i)] = q[slots[i]];
    return c.forward(qc).translation();
  };
  return (tip(I.index_tip, I.index_q) - tip(I.thumb_tip, I.thumb_q)).norm();
}

Eigen::Isometry3d PickPlaceHandEnv::object_pose() const {
  const sim::Vec3 p = impl_->arm.scene().body_pos(impl_->object_body);
  const sim::Mat3 R = impl_->arm.scene().body_xmat(impl_->object_body);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = R[static_cast<size_t>(3 * r + c)];
  return T;
}

std::array<double, PickPlaceHandEnv::kFingers> PickPlaceHandEnv::finger_forces() const {
  std::array<double, kFingers> f{};
  for (size_t i = 0; i < f.size(); ++i) f[i] = impl_->pad_force(impl_->finger_pad[i][0]) + impl_->pad_force(impl_->finger_pad[i][1]);
  return f;
}

double PickPlaceHandEnv::palm_force() const {
  double f = 0;
  for (int p : impl_->palm_pad) f += impl_->pad_force(p);
  return f;
}

bool PickPlaceHandEnv::object_touches_hand() const {
  const Impl& I = *impl_;
  const mjModel* m = I.arm.scene().model();
  const mjData* d = I.arm.scene().data();
  for (int i = 0; i < d->ncon; ++i) {
    const int b1 = m->geom_bodyid[d->contact[i].geom1], b2 = m->geom_bodyid[d->contact[i].geom2];
    if ((b1 == I.object_body && I.arm.is_robot_body(b2)) || (b2 == I.object_body && I.arm.is_robot_body(b1))) return true;
  }
  return false;
}

bool PickPlaceHandEnv::object_on_plate() const {
  const Impl& I = *impl_;
  const Eigen::Isometry3d T = object_pose();
  const Eigen::Vector3d p = T.translation();
  const double dxy = std::hypot(p.x() - I.task().plate_xy[0], p.y() - I.task().plate_xy[1]);
  const bool upright = T.linear()(2, 2) > 0.9;
  const double bottom = p.z() - I.object->size[2] / 2;
  const sim::Vec3 v = I.arm.scene().body_linear_velocity(I.object_body);
  const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return upright && dxy <= I.task().plate_radius - 0.01 && bottom > plate_top() - 0.006 && bottom < plate_top() + 0.01 && speed < 0.03;
}

}  // namespace vtla::bench
