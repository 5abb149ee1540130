// The scripted pick-and-place expert (docs/tasks.md, "Scripted expert"), for rigid and soft
// objects: a phase machine over an object view (object_view.hpp) that moves a Cartesian target at
// a capped, seeded speed and emits the effector's 10-D action toward it each step. Touch decides
// the grip: with it the fingers close until both pads press with a target force, and a failed
// grasp (no force on a pad, or the object not rising with the gripper) is retried with a firmer
// grip; without it the fingers close to the width vision gives minus a fixed squeeze, and nothing
// is checked.
#include <algorithm>
#include <cmath>
#include <random>

#include "tasks/common/expert_motion.hpp"
#include "tasks/common/geometry.hpp"
#include "tasks/pick_place/object_view.hpp"
#include "vtla/tasks/pick_place.hpp"
#include "vtla/tasks/pick_place_soft.hpp"

namespace vtla::tasks {

namespace {

using detail::uniform;

enum class Phase { Approach, Descend, Close, Lift, Transport, Lower, Release, Retreat, Hold, Reopen };
constexpr const char* kPhaseNames[] = {"approach", "descend", "close",   "lift", "transport",
                                       "lower",    "release", "retreat", "hold", "reopen"};

}  // namespace

struct PickPlaceExpert::Impl {
  Impl(std::unique_ptr<detail::ObjectView> v, const ArmTaskEnv& env, ExpertOptions options)
      : view(std::move(v)), style(view->style()), opt(options) {
    rng.seed(options.seed ^ style.seed_mix);
    speed = uniform(rng, style.speed[0], style.speed[1]);
    close_rate = uniform(rng, style.close_rate[0], style.close_rate[1]);
    pause = std::round(uniform(rng, 3, 8));
    force = uniform(rng, 2.5, 3.5);
    new_offset();
    target.start_at(env.tcp_pose());
    width = env.gripper_width();
    plan_grasp();
  }

  std::unique_ptr<detail::ObjectView> view;
  const detail::GripStyle& style;
  ExpertOptions opt;
  std::mt19937_64 rng;
  detail::PhaseClock<Phase> clock{Phase::Approach, kPhaseNames};
  int retries = 0;
  // Seeded style of this demonstration.
  double speed = 0.22, close_rate = 0.0015, pause = 4, force = 3.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // grasp point noise
  // The commanded target and opening.
  detail::ToolTarget target;
  double width = 0.085;
  // The plan and measurements of the current attempt.
  double grasp_z = 0.0, seen_width = 0.06, tcp_over_bottom = 0.0, lift_obj_z0 = 0.0, lift_tcp_z0 = 0.0;

  bool move(const ArmTaskEnv& env) { return target.move(env.tcp_pose().translation(), env.dt(), speed, clock.timer); }

  void new_offset() {
    offset = Eigen::Vector3d(uniform(rng, -0.003, 0.003), uniform(rng, -0.003, 0.003),
                             uniform(rng, style.offset_z[0], style.offset_z[1]));
  }

  // Above the object's grasp point, the gripper across its narrow side.
  void plan_grasp() {
    const Eigen::Vector3d c = view->position();
    const double bottom = view->bottom();
    grasp_z = bottom + view->grasp_height() + offset.z();
    const double phi = view->grasp_yaw();
    seen_width = view->seen_width(phi);
    target.goal_q = Eigen::Quaterniond(detail::tool_down(phi));
    target.goal = Eigen::Vector3d(c.x() + offset.x(), c.y() + offset.y(), grasp_z + 0.10);
  }

  void start_lift(const ArmTaskEnv& env) {
    lift_obj_z0 = view->position().z();
    lift_tcp_z0 = env.tcp_pose().translation().z();
    target.goal.z() = grasp_z + 0.10;
    clock.go(Phase::Lift);
  }

  void retry() {
    ++retries;
    force *= 1.6;
    clock.go(Phase::Reopen);
  }

  void close_with_touch(const ArmTaskEnv& env, const std::array<double, 2>& f) {
    const bool both = f[0] >= force && f[1] >= force;
    const bool touching = std::max(f[0], f[1]) >= style.contact;
    if (!both) width = std::max(0.0, width - (style.slow_after_touch && touching ? close_rate / 3 : close_rate));
    const double opening = style.miss_by_command ? width : env.gripper_width();
    if (both && clock.timer > 3) {
      start_lift(env);
    } else if (opening < seen_width - style.miss_margin && !touching) {
      retry();  // closed past the object without feeling it: a missed grasp
    } else if (style.lift_when_closed && width <= 0.0 && clock.timer > 30) {
      start_lift(env);
    }
  }

  void close_blind(const ArmTaskEnv& env) {
    const double goal_width = std::max(0.0, seen_width - kBlindSqueeze);
    width = detail::close_by(width, close_rate, goal_width);
    if (width <= goal_width && clock.timer > 12 + pause) start_lift(env);
  }

  // After the lift: check the grasp (touch), then carry the object over the plate.
  void check_lift(const ArmTaskEnv& env, const std::array<double, 2>& f) {
    const double obj_rise = view->position().z() - lift_obj_z0;
    const double tcp_rise = env.tcp_pose().translation().z() - lift_tcp_z0;
    const bool held = f[0] >= style.contact && f[1] >= style.contact && obj_rise > 0.8 * tcp_rise;
    if (opt.touch && !held && retries < opt.max_retries) {
      retry();
      return;
    }
    const Eigen::Vector3d t = env.tcp_pose().translation(), c = view->position();
    tcp_over_bottom = t.z() - view->bottom();
    const std::array<double, 2> plate = env.plate_xy();
    target.goal = Eigen::Vector3d(plate[0] - (c.x() - t.x()) + uniform(rng, -0.008, 0.008),
                                  plate[1] - (c.y() - t.y()) + uniform(rng, -0.008, 0.008), target.p.z());
    clock.go(Phase::Transport);
  }
};

PickPlaceExpert::PickPlaceExpert(const PickPlaceEnv& env, ExpertOptions options)
    : impl_(std::make_unique<Impl>(detail::rigid_object_view(env), env, options)) {}
PickPlaceExpert::PickPlaceExpert(const SoftPickPlaceEnv& env, ExpertOptions options)
    : impl_(std::make_unique<Impl>(detail::soft_object_view(env), env, options)) {}
PickPlaceExpert::~PickPlaceExpert() = default;
PickPlaceExpert::PickPlaceExpert(PickPlaceExpert&&) noexcept = default;
int PickPlaceExpert::retries() const { return impl_->retries; }
std::string PickPlaceExpert::phase() const { return impl_->clock.name(); }

Eigen::VectorXd PickPlaceExpert::act(const ArmTaskEnv& env) {
  Impl& I = *impl_;
  const double max_w = env.effector().action_space().high.back();
  const std::array<double, 2> f = env.pad_normal_forces();
  I.clock.tick();
  switch (I.clock.phase) {
    case Phase::Approach:
      I.width = detail::open_by(I.width, 0.003, max_w);
      if (I.move(env)) {
        I.target.goal.z() = I.grasp_z;
        I.clock.go(Phase::Descend);
      }
      break;
    case Phase::Descend:
      if (I.move(env) && I.clock.timer > I.pause) I.clock.go(Phase::Close);
      break;
    case Phase::Close:
      if (I.opt.touch) I.close_with_touch(env, f);
      else I.close_blind(env);
      break;
    case Phase::Lift:
      if (I.move(env) && I.clock.timer > I.pause) I.check_lift(env, f);
      break;
    case Phase::Transport:
      // Touch notices a drop on the way (both pads lose the object) and starts over.
      if (I.opt.touch && std::max(f[0], f[1]) < I.style.contact && I.retries < I.opt.max_retries) {
        I.retry();
        break;
      }
      if (I.move(env)) {
        I.target.goal.z() = env.plate_top() + I.tcp_over_bottom + 0.004;
        I.clock.go(Phase::Lower);
      }
      break;
    case Phase::Lower:
      if (I.move(env) && I.clock.timer > I.pause) I.clock.go(Phase::Release);
      break;
    case Phase::Release:
      I.width = detail::open_by(I.width, 0.002, max_w);
      if (I.width >= max_w && I.clock.timer > I.pause) {
        I.target.goal.z() += 0.10;
        I.clock.go(Phase::Retreat);
      }
      break;
    case Phase::Retreat:
      if (I.move(env)) I.clock.go(Phase::Hold);
      break;
    case Phase::Hold:
      break;
    case Phase::Reopen:
      // Open, rise and plan the next attempt from where the object is now.
      I.width = detail::open_by(I.width, 0.003, max_w);
      I.target.goal.z() = std::max(I.target.goal.z(), I.grasp_z + 0.08);
      if (I.move(env) && I.width >= max_w) {
        I.new_offset();
        I.plan_grasp();
        I.clock.go(Phase::Approach);
      }
      break;
  }
  return detail::gripper_action(env, I.target, I.width);
}

}  // namespace vtla::tasks
