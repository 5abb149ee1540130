// The scripted pick-and-place expert (docs/sim.md, "Scripted expert"): a phase machine over
// privileged poses that moves a Cartesian target at a capped, seeded speed and emits the
// effector's 10-D action toward it each step. Touch decides the grip: with it the fingers close
// until both pads press with a target force, and a failed grasp (no force on a pad, or the object
// not rising with the gripper) is retried with a firmer grip; without it the fingers close to a
// width seen by vision minus a fixed squeeze, and nothing is checked.
#include <algorithm>
#include <cmath>
#include <random>

#include "bench_geometry.hpp"
#include "vtla/bench_pick_place.hpp"
#include "vtla/core/error.hpp"

namespace vtla::bench {

namespace {

using detail::tool_down;
using detail::uniform;

enum class Phase { Approach, Descend, Close, Lift, Transport, Lower, Release, Retreat, Hold, Reopen };

const char* phase_name(Phase p) {
  switch (p) {
    case Phase::Approach: return "approach";
    case Phase::Descend: return "descend";
    case Phase::Close: return "close";
    case Phase::Lift: return "lift";
    case Phase::Transport: return "transport";
    case Phase::Lower: return "lower";
    case Phase::Release: return "release";
    case Phase::Retreat: return "retreat";
    case Phase::Hold: return "hold";
    case Phase::Reopen: return "reopen";
  }
  return "?";
}



// The gripper yaw that closes across the object's narrow horizontal side, folded into
// (-pi/2, pi/2] (the gripper is symmetric under a half turn).
double grasp_yaw(const PickPlaceEnv& env) {
  const Eigen::Matrix3d R = env.object_pose().linear();
  const ObjectSpec& o = env.object();
  const Eigen::Vector3d axis = (o.shape == "box" && o.size[0] > o.size[1]) ? R.col(1) : R.col(0);
  double phi = o.shape == "cylinder" ? 0.0 : std::atan2(axis.y(), axis.x());
  while (phi > M_PI / 2) phi -= M_PI;
  while (phi <= -M_PI / 2) phi += M_PI;
  return phi;
}

constexpr double kContact = 0.3;  // N: a pad feels the object

}  // namespace

struct ScriptedExpert::Impl {
  ExpertOptions opt;
  std::mt19937_64 rng;
  Phase phase = Phase::Approach;
  int timer = 0, retries = 0;
  // Seeded style of this demonstration.
  double speed = 0.22, close_rate = 0.0015, pause = 4, force = 3.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // grasp point noise
  // The commanded target.
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
  double width = 0.085;
  // Waypoints and measurements of the current attempt.
  Eigen::Vector3d goal;
  Eigen::Quaterniond goal_q;
  double grasp_z = 0.0, tcp_over_bottom = 0.0, lift_obj_z0 = 0.0, lift_tcp_z0 = 0.0;
  Eigen::Vector2d obj_in_tcp = Eigen::Vector2d::Zero();

  void go(Phase next) {
    phase = next;
    timer = 0;
  }

  // Moves the command toward goal at a speed capped by `speed` and slowed near the goal;
  // true once the command is there and the tool has followed.
  bool move(const PickPlaceEnv& env, double dt) {
    const Eigen::Vector3d d = goal - p;
    const double dist = d.norm();
    const double v = std::min(speed, 0.02 + 3.0 * dist);
    p += dist > v * dt ? Eigen::Vector3d(d * (v * dt / dist)) : d;
    const double ang = q.angularDistance(goal_q);
    const double rate = 1.5 * dt;
    q = ang > rate ? q.slerp(rate / ang, goal_q) : goal_q;
    const double err = (env.tcp_pose().translation() - p).norm();
    return (goal - p).norm() < 1e-6 && q.angularDistance(goal_q) < 1e-6 && (err < 0.006 || timer > 45);
  }

  void plan_grasp(const PickPlaceEnv& env) {
    const ObjectSpec& o = env.object();
    const Eigen::Vector3d c = env.object_pose().translation();
    const double bottom = c.z() - o.size[2] / 2;
    // The pads' centre at the object's middle, but low enough on tall objects that the gripper's
    // body stays above the object's top, and high enough that the finger tips clear the table.
    const double h = std::max({o.size[2] / 2, o.size[2] - 0.028, 0.022});
    grasp_z = bottom + h + offset.z();
    goal_q = Eigen::Quaterniond(tool_down(grasp_yaw(env)));
    goal = Eigen::Vector3d(c.x() + offset.x(), c.y() + offset.y(), grasp_z + 0.10);
  }
};

ScriptedExpert::ScriptedExpert(const PickPlaceEnv& env, ExpertOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.opt = options;
  I.rng.seed(options.seed ^ 0x5DEECE66Dull);
  I.speed = uniform(I.rng, 0.17, 0.27);
  I.close_rate = uniform(I.rng, 0.001, 0.002);
  I.pause = std::round(uniform(I.rng, 3, 8));
  I.force = uniform(I.rng, 2.5, 3.5);
  I.offset = Eigen::Vector3d(uniform(I.rng, -0.003, 0.003), uniform(I.rng, -0.003, 0.003), uniform(I.rng, -0.004, 0.002));
  const Eigen::Isometry3d T = env.tcp_pose();
  I.p = T.translation();
  I.q = Eigen::Quaterniond(T.linear());
  I.width = env.gripper_width();
  I.plan_grasp(env);
}

ScriptedExpert::~ScriptedExpert() = default;
int ScriptedExpert::retries() const { return impl_->retries; }
std::string ScriptedExpert::phase() const { return phase_name(impl_->phase); }

Eigen::VectorXd ScriptedExpert::act(const PickPlaceEnv& env) {
  Impl& I = *impl_;
  const double dt = env.dt();
  const double max_w = env.effector().action_space().high.back();
  const ObjectSpec& o = env.object();
  const double seen_width = std::min(o.size[0], o.size[1]);  // what vision tells
  const std::array<double, 2> f = env.pad_normal_forces();
  ++I.timer;
  auto retry = [&] {
    ++I.retries;
    I.force *= 1.6;
    I.go(Phase::Reopen);
  };
  switch (I.phase) {
    case Phase::Approach:
      I.width = std::min(max_w, I.width + 0.003);
      if (I.move(env, dt)) {
        I.goal.z() = I.grasp_z;
        I.go(Phase::Descend);
      }
      break;
    case Phase::Descend:
      if (I.move(env, dt) && I.timer > I.pause) I.go(Phase::Close);
      break;
    case Phase::Close:
      if (I.opt.touch) {
        const bool both = f[0] >= I.force && f[1] >= I.force;
        if (!both) I.width = std::max(0.0, I.width - I.close_rate);
        if (both && I.timer > 3) {
          I.lift_obj_z0 = env.object_pose().translation().z();
          I.lift_tcp_z0 = env.tcp_pose().translation().z();
          I.goal.z() = I.grasp_z + 0.10;
          I.go(Phase::Lift);
        } else if (env.gripper_width() < seen_width - 0.025 && std::max(f[0], f[1]) < kContact) {
          retry();  // closed past the object without feeling it: a missed grasp
        }
      } else {
        const double target = std::max(0.0, seen_width - 0.006);
        I.width = std::max(target, I.width - I.close_rate);
        if (I.width <= target && I.timer > 12 + I.pause) {
          I.lift_obj_z0 = env.object_pose().translation().z();
          I.lift_tcp_z0 = env.tcp_pose().translation().z();
          I.goal.z() = I.grasp_z + 0.10;
          I.go(Phase::Lift);
        }
      }
      break;
    case Phase::Lift:
      if (I.move(env, dt) && I.timer > I.pause) {
        const double obj_rise = env.object_pose().translation().z() - I.lift_obj_z0;
        const double tcp_rise = env.tcp_pose().translation().z() - I.lift_tcp_z0;
        const bool held = f[0] >= kContact && f[1] >= kContact && obj_rise > 0.8 * tcp_rise;
        if (I.opt.touch && !held && I.retries < I.opt.max_retries) {
          retry();
          break;
        }
        const Eigen::Vector3d t = env.tcp_pose().translation(), c = env.object_pose().translation();
        I.tcp_over_bottom = t.z() - (c.z() - o.size[2] / 2);
        I.obj_in_tcp = Eigen::Vector2d(c.x() - t.x(), c.y() - t.y());
        const std::array<double, 2> plate = env.plate_xy();
        I.goal = Eigen::Vector3d(plate[0] - I.obj_in_tcp.x() + uniform(I.rng, -0.008, 0.008),
                                 plate[1] - I.obj_in_tcp.y() + uniform(I.rng, -0.008, 0.008), I.p.z());
        I.go(Phase::Transport);
      }
      break;
    case Phase::Transport:
      // Touch notices a drop on the way (both pads lose the object) and starts over.
      if (I.opt.touch && std::max(f[0], f[1]) < kContact && I.retries < I.opt.max_retries) {
        retry();
        break;
      }
      if (I.move(env, dt)) {
        I.goal.z() = env.plate_top() + I.tcp_over_bottom + 0.004;
        I.go(Phase::Lower);
      }
      break;
    case Phase::Lower:
      if (I.move(env, dt) && I.timer > I.pause) I.go(Phase::Release);
      break;
    case Phase::Release:
      I.width = std::min(max_w, I.width + 0.002);
      if (I.width >= max_w && I.timer > I.pause) {
        I.goal.z() += 0.10;
        I.go(Phase::Retreat);
      }
      break;
    case Phase::Retreat:
      if (I.move(env, dt)) I.go(Phase::Hold);
      break;
    case Phase::Hold:
      break;
    case Phase::Reopen:
      // Open, rise and plan the next attempt from where the object is now.
      I.width = std::min(max_w, I.width + 0.003);
      I.goal.z() = std::max(I.goal.z(), I.grasp_z + 0.08);
      if (I.move(env, dt) && I.width >= max_w) {
        I.offset = Eigen::Vector3d(uniform(I.rng, -0.003, 0.003), uniform(I.rng, -0.003, 0.003), uniform(I.rng, -0.004, 0.002));
        I.plan_grasp(env);
        I.go(Phase::Approach);
      }
      break;
  }
  EffectorCommand cmd;
  cmd.tool_pose = Eigen::Isometry3d::Identity();
  cmd.tool_pose.linear() = I.q.normalized().toRotationMatrix();
  cmd.tool_pose.translation() = I.p;
  cmd.gripper_width = I.width;
  return env.effector().encode_action(cmd, env.robot_state());
}

}  // namespace vtla::bench
