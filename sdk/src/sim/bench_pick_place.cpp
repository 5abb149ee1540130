// pick_place_gripper's environment: the scene (table, plate, one object with seeded mass and
// friction, the UR5 + gripper with position actuators and a wrist camera), action execution
// through the end-effector plugin (decode + IK -> joint targets), observations and success.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "bench_arm.hpp"
#include "bench_geometry.hpp"
#include "vtla/bench_pick_place.hpp"
#include "vtla/core/error.hpp"
#include "vtla/sim.hpp"

namespace vtla::bench {

namespace {

using detail::tool_down;
using detail::uniform;


}  // namespace

struct PickPlaceEnv::Impl {
  detail::ArmRig arm;
  const ObjectSpec* object = nullptr;
  int object_body = -1;
  double mass = 0, friction = 0;
  Eigen::VectorXd home_q;

  Impl(const TaskConfig& task, std::shared_ptr<const EndEffector> eef, bool render) : arm(task, std::move(eef), render) {}
  const TaskConfig& task() const { return arm.task(); }

  std::string build_xml(const ObjectSpec& o, const Eigen::Vector3d& pos, double yaw) const {
    const TaskConfig& task = this->task();
    sim::SceneBuilder b(task.name);
    arm.add_tabletop(b);
    arm.add_plate(b);
    detail::add_rigid_object(b, o, pos, yaw, mass, friction);
    return arm.finish_scene(b, detail::kBaseShoulderExclude, detail::kGripperWristBody, detail::kGripperWristCamera);
  }

  double grasp_width() const { return std::min(object->size[0], object->size[1]); }
};

PickPlaceEnv::PickPlaceEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render)
    : impl_(std::make_unique<Impl>(task, std::move(effector), render)) {
  Impl& I = *impl_;
  if (I.arm.effector().action_space().dim != 10)
    throw Error(task.source, task.name + " needs a 10-D parallel-gripper action space; the effector has " +
                                 std::to_string(I.arm.effector().action_space().dim));
  for (const ObjectSpec& o : task.objects)
    if (o.shape != "box" && o.shape != "cylinder")
      throw Error(o.node.loc().str(), "object '" + o.name + "': shape must be box or cylinder, got '" + o.shape + "'");
  // The home pose: tool down 30 cm above the table in front of the robot, elbow up.
  Eigen::Isometry3d home = Eigen::Isometry3d::Identity();
  home.linear() = tool_down(0.0);
  home.translation() = Eigen::Vector3d(0.40, 0.0, 0.30);
  I.home_q = I.arm.solve_home(home);
}

PickPlaceEnv::~PickPlaceEnv() = default;

void PickPlaceEnv::reset(const std::string& object, uint64_t seed, int cell) {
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
  // Let the object settle on the table with the arm held at home, gripper open.
  I.arm.home(I.home_q, I.arm.open_effector_q(I.home_q), 2 * task.substeps);
}

TaskObservation PickPlaceEnv::observe() { return impl_->arm.observe(prompt()); }

void PickPlaceEnv::step(const Eigen::VectorXd& action) {
  Impl& I = *impl_;
  I.arm.execute(action);
  if (I.arm.failure.empty() && object_on_plate() && !object_touches_pads() &&
      gripper_width() >= std::min(I.grasp_width() + 0.01, 0.08))
    I.arm.latch_success();
}

bool PickPlaceEnv::done() const { return impl_->arm.done(); }
bool PickPlaceEnv::success() const { return impl_->arm.success; }
int PickPlaceEnv::steps() const { return impl_->arm.steps; }
int PickPlaceEnv::success_step() const { return impl_->arm.success_step; }
const std::string& PickPlaceEnv::failure() const { return impl_->arm.failure; }
std::string PickPlaceEnv::prompt() const { return "pick up the " + impl_->object->label + " and move it to the plate"; }
const std::string& PickPlaceEnv::object_name() const { return impl_->object->name; }
RobotState PickPlaceEnv::robot_state() const { return impl_->arm.state(); }
Eigen::Isometry3d PickPlaceEnv::tcp_pose() const { return impl_->arm.tcp_pose(); }
double PickPlaceEnv::gripper_width() const { return impl_->arm.state().effector_q.sum(); }
std::vector<uint8_t> PickPlaceEnv::render(const std::string& camera) { return impl_->arm.render(camera); }
const ObjectSpec& PickPlaceEnv::object() const { return *impl_->object; }
double PickPlaceEnv::object_mass() const { return impl_->mass; }
double PickPlaceEnv::object_friction() const { return impl_->friction; }
std::array<double, 2> PickPlaceEnv::plate_xy() const { return impl_->task().plate_xy; }
double PickPlaceEnv::plate_top() const { return 2 * detail::kPlateHalfHeight; }
const TaskConfig& PickPlaceEnv::task() const { return impl_->task(); }
const EndEffector& PickPlaceEnv::effector() const { return impl_->arm.effector(); }

Eigen::Isometry3d PickPlaceEnv::object_pose() const {
  const sim::Vec3 p = impl_->arm.scene().body_pos(impl_->object_body);
  const sim::Mat3 R = impl_->arm.scene().body_xmat(impl_->object_body);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = R[static_cast<size_t>(3 * r + c)];
  return T;
}

std::array<double, 2> PickPlaceEnv::pad_normal_forces() const {
  std::array<double, 2> f{0, 0};
  const auto& pads = impl_->arm.rig().pads();
  for (size_t i = 0; i < pads.size() && i < 2; ++i) f[i] = pads[i].total(impl_->arm.scene()).fz;
  return f;
}

bool PickPlaceEnv::object_touches_pads() const {
  for (const auto& pad : impl_->arm.rig().pads())
    for (const auto& c : pad.contacts(impl_->arm.scene()))
      if (c.other_geom >= 0 && impl_->arm.scene().geom_body(c.other_geom) == impl_->object_body) return true;
  return false;
}

std::vector<std::string> PickPlaceEnv::contact_pairs() const {
  const mjModel* m = impl_->arm.scene().model();
  const mjData* d = impl_->arm.scene().data();
  std::vector<std::string> out;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    out.push_back(impl_->arm.scene().body_name(m->geom_bodyid[c.geom1]) + "/" + impl_->arm.scene().body_name(m->geom_bodyid[c.geom2]));
  }
  return out;
}

bool PickPlaceEnv::object_on_plate() const {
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
