// pick_place_hand's environment: the scene (table, plate, one bottle with seeded mass and friction,
// the UR5 + 16-joint hand with 11 pads and a wrist camera on the palm), the hand's opening, its pad
// forces and its success test (docs/tasks.md, "pick_place_hand"); the rest is ArmTaskEnv.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>

#include "tasks/common/arm_rig.hpp"
#include "tasks/common/geometry.hpp"
#include "vtla/tasks/pick_place_hand.hpp"
#include "vtla/core/error.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::tasks {

namespace {

using detail::palm_facing;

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
  Eigen::VectorXd home_q, open_q;
  // Indices into the rig's pads.
  std::array<std::array<int, 2>, kFingers> finger_pad{};
  std::array<int, 3> palm_pad{};
  // Forward kinematics of the fingertips in the hand frame, for the hand's opening.
  KinematicChain index_tip, thumb_tip;
  std::vector<int> index_q, thumb_q;  // their joints' positions in effector_q
};

PickPlaceHandEnv::PickPlaceHandEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render)
    : ArmTaskEnv(task, std::move(effector), render), impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  const EndEffector& eef = this->effector();
  const std::vector<std::string> joints = eef.effector_joint_names();
  if (eef.action_space().dim != 25 || joints.size() != 16)
    throw Error(task.source, task.name + " needs the 25-D dexterous-hand action space (16 hand joints); the effector has " +
                                 std::to_string(eef.action_space().dim));
  for (const ObjectSpec& o : task.objects)
    if (o.shape != "box" && o.shape != "cylinder")
      throw Error(o.node.loc().str(), "object '" + o.name + "': shape must be box or cylinder, got '" + o.shape + "'");
  // The layout's pads the grasp logic reads, by name.
  auto pad_index = [&](const std::string& name) {
    const int i = arm().layout().pad_index(name);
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
  I.home_q = arm().solve_home(home);
}

PickPlaceHandEnv::~PickPlaceHandEnv() = default;

Eigen::VectorXd PickPlaceHandEnv::open_hand() const { return impl_->open_q; }

void PickPlaceHandEnv::reset(const std::string& name, uint64_t seed, int cell) {
  const Impl& I = *impl_;
  const EpisodeStart s = begin_episode(name, seed, cell);
  const ObjectSpec& o = object();
  sim::SceneBuilder b(task().name);
  arm().add_tabletop(b);
  arm().add_plate(b);
  detail::add_rigid_object(b, o, Eigen::Vector3d(s.xy[0], s.xy[1], o.size[2] / 2 + 1e-4), s.yaw, object_mass(),
                           object_friction());
  // The wrist camera sits on the palm's heel, in front of the palm, looking along the palm
  // normal (hand +x) with the index side (hand +y) up.
  arm().load(arm().finish_scene(b, "", "hand_base_link", "pos=\"0.035 0 -0.01\" xyaxes=\"0 0 1 0 1 0\" fovy=\"75\""));
  find_object_body("object");
  // The hand's links touch each other at the knuckles and the thumb's base: the robot's geoms
  // collide with the world (table, plate, object) but not with one another.
  mjModel* m = arm().scene().model();
  for (int g = 0; g < m->ngeom; ++g)
    if (arm().is_robot_body(m->geom_bodyid[g])) {
      m->geom_contype[g] = 2;
      m->geom_conaffinity[g] = 1;
    }
  // Let the object settle with the arm held at home, the hand open.
  arm().home(I.home_q, I.open_q, 2 * task().substeps);
}

bool PickPlaceHandEnv::succeeded() const { return object_on_plate() && !object_touches_hand(); }

double PickPlaceHandEnv::gripper_width() const {
  const Impl& I = *impl_;
  const Eigen::VectorXd q = robot_state().effector_q;
  auto tip = [&](const KinematicChain& c, const std::vector<int>& slots) {
    Eigen::VectorXd qc(static_cast<Eigen::Index>(slots.size()));
    for (size_t i = 0; i < slots.size(); ++i) qc[static_cast<Eigen::Index>(i)] = q[slots[i]];
    return c.forward(qc).translation();
  };
  return (tip(I.index_tip, I.index_q) - tip(I.thumb_tip, I.thumb_q)).norm();
}

std::array<double, PickPlaceHandEnv::kFingers> PickPlaceHandEnv::finger_forces() const {
  std::array<double, kFingers> f{};
  for (size_t i = 0; i < f.size(); ++i) f[i] = pad_force(impl_->finger_pad[i][0]) + pad_force(impl_->finger_pad[i][1]);
  return f;
}

double PickPlaceHandEnv::palm_force() const {
  double f = 0;
  for (int p : impl_->palm_pad) f += pad_force(p);
  return f;
}

bool PickPlaceHandEnv::object_touches_hand() const {
  const mjModel* m = arm().scene().model();
  const mjData* d = arm().scene().data();
  for (int i = 0; i < d->ncon; ++i) {
    const int b1 = m->geom_bodyid[d->contact[i].geom1], b2 = m->geom_bodyid[d->contact[i].geom2];
    if ((b1 == object_body() && arm().is_robot_body(b2)) || (b2 == object_body() && arm().is_robot_body(b1))) return true;
  }
  return false;
}

}  // namespace vtla::tasks
