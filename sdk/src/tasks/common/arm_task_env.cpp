// The half of every arm task that is not its own (vtla/tasks/arm_task_env.hpp).
#include "vtla/tasks/arm_task_env.hpp"

#include <algorithm>
#include <cmath>

#include "tasks/common/arm_rig.hpp"
#include "tasks/common/geometry.hpp"
#include "vtla/core/error.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::tasks {

ArmTaskEnv::ArmTaskEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render)
    : arm_(std::make_unique<detail::ArmRig>(task, std::move(effector), render)) {}

ArmTaskEnv::~ArmTaskEnv() = default;

ArmTaskEnv::EpisodeStart ArmTaskEnv::begin_episode(const std::string& object, uint64_t seed, int cell) {
  const TaskConfig& t = task();
  object_ = &t.object(object);
  EpisodeStart s{std::mt19937_64(seed)};
  mass_ = detail::uniform(s.rng, object_->mass[0], object_->mass[1]);
  friction_ = detail::uniform(s.rng, object_->friction[0], object_->friction[1]);
  s.xy = t.grid_xy(cell);
  s.yaw = detail::uniform(s.rng, -t.yaw_jitter, t.yaw_jitter);
  object_body_ = -1;
  return s;
}

void ArmTaskEnv::find_object_body(const std::string& body_name) { object_body_ = arm_->scene().body(body_name); }

TaskObservation ArmTaskEnv::observe() {
  TaskObservation o = arm_->observe(prompt());
  if (camera_blanked("base")) std::fill(o.base_rgb.begin(), o.base_rgb.end(), uint8_t{0});
  if (camera_blanked("wrist")) std::fill(o.wrist_rgb.begin(), o.wrist_rgb.end(), uint8_t{0});
  return o;
}

std::vector<uint8_t> ArmTaskEnv::render(const std::string& camera) {
  std::vector<uint8_t> rgb = arm_->render(camera);
  if (camera_blanked(camera)) std::fill(rgb.begin(), rgb.end(), uint8_t{0});
  return rgb;
}

void ArmTaskEnv::step(const Eigen::VectorXd& action) {
  arm_->execute(action);
  after_step();
}

void ArmTaskEnv::step(const EffectorCommand& command) {
  arm_->execute(command);
  after_step();
}

void ArmTaskEnv::after_step() {
  if (arm_->failure.empty() && succeeded()) arm_->latch_success();
}

bool ArmTaskEnv::camera_blanked(const std::string&) const { return false; }

bool ArmTaskEnv::is_object_geom(int geom) const { return arm_->scene().geom_body(geom) == object_body_; }

bool ArmTaskEnv::done() const { return arm_->done(); }
bool ArmTaskEnv::success() const { return arm_->success; }
int ArmTaskEnv::steps() const { return arm_->steps; }
int ArmTaskEnv::success_step() const { return arm_->success_step; }
const std::string& ArmTaskEnv::failure() const { return arm_->failure; }
std::string ArmTaskEnv::prompt() const { return "pick up the " + object().label + " and move it to the plate"; }
const std::string& ArmTaskEnv::object_name() const { return object().name; }
RobotState ArmTaskEnv::robot_state() const { return arm_->state(); }
Eigen::Isometry3d ArmTaskEnv::tcp_pose() const { return arm_->tcp_pose(); }
double ArmTaskEnv::gripper_width() const { return arm_->state().effector_q.sum(); }
const TaskConfig& ArmTaskEnv::task() const { return arm_->task(); }
const EndEffector& ArmTaskEnv::effector() const { return arm_->effector(); }

const ObjectSpec& ArmTaskEnv::object() const {
  if (!object_) throw Error(task().source, "no episode yet: reset() the environment first");
  return *object_;
}
double ArmTaskEnv::object_mass() const { return mass_; }
double ArmTaskEnv::object_friction() const { return friction_; }
std::array<double, 2> ArmTaskEnv::plate_xy() const { return task().plate_xy; }
double ArmTaskEnv::plate_top() const { return 2 * detail::kPlateHalfHeight; }

Eigen::Isometry3d ArmTaskEnv::object_pose() const {
  const sim::Vec3 p = arm_->scene().body_pos(object_body_);
  const sim::Mat3 R = arm_->scene().body_xmat(object_body_);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) T.linear()(r, c) = R[static_cast<size_t>(3 * r + c)];
  return T;
}

bool ArmTaskEnv::object_on_plate() const {
  const Eigen::Isometry3d T = object_pose();
  const Eigen::Vector3d p = T.translation();
  const double dxy = std::hypot(p.x() - task().plate_xy[0], p.y() - task().plate_xy[1]);
  const bool upright = T.linear()(2, 2) > 0.9;
  const double bottom = p.z() - object().size[2] / 2;
  const sim::Vec3 v = arm_->scene().body_linear_velocity(object_body_);
  const double speed = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  return upright && dxy <= task().plate_radius - 0.01 && bottom > plate_top() - 0.006 && bottom < plate_top() + 0.01 &&
         speed < 0.03;
}

double ArmTaskEnv::pad_force(int pad) const { return arm_->rig().pads()[static_cast<size_t>(pad)].total(arm_->scene()).fz; }

std::array<double, 2> ArmTaskEnv::pad_normal_forces() const {
  std::array<double, 2> f{0, 0};
  const size_t pads = arm_->rig().pads().size();
  for (size_t i = 0; i < pads && i < 2; ++i) f[i] = pad_force(static_cast<int>(i));
  return f;
}

bool ArmTaskEnv::object_touches_pads() const {
  for (const auto& pad : arm_->rig().pads())
    for (const auto& c : pad.contacts(arm_->scene()))
      if (c.other_geom >= 0 && is_object_geom(c.other_geom)) return true;
  return false;
}

}  // namespace vtla::tasks
