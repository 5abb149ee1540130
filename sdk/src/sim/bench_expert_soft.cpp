// The scripted expert for soft objects (docs/sim.md, "pick_place_soft"): the pick-and-place phase
// machine of bench_expert.cpp over the soft body's particles (centroid, extent, principal axis).
// A soft object gives under the fingers, so a width says little about the grip: with touch the
// fingers close slowly until both pads press with a target force, whatever width that takes; a
// failed grasp (no force, or the object not rising with the gripper) is retried with a firmer
// target. Without touch the fingers close to the width vision gives minus a fixed squeeze, which
// on a squashy object yields little force, and nothing is checked.
#include <algorithm>
#include <cmath>
#include <random>

#include "bench_geometry.hpp"
#include "vtla/bench_pick_place_soft.hpp"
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

// The gripper yaw that closes across the narrow horizontal side (perpendicular to the particles'
// principal axis), folded into (-pi/2, pi/2].
double grasp_yaw(const SoftPickPlaceEnv& env) {
  double phi = env.object_long_axis_yaw() + M_PI / 2;
  while (phi > M_PI / 2) phi -= M_PI;
  while (phi <= -M_PI / 2) phi += M_PI;
  return phi;
}

constexpr double kContact = 0.2;  // N: a pad feels the object

}  // namespace

struct SoftScriptedExpert::Impl {
  ExpertOptions opt;
  std::mt19937_64 rng;
  Phase phase = Phase::Approach;
  int timer = 0, retries = 0;
  // Seeded style of this demonstration.
  double speed = 0.22, close_rate = 0.0012, pause = 4, force = 3.0;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  // The commanded target.
  Eigen::Vector3d p;
  Eigen::Quaterniond q;
  double width = 0.085;
  Eigen::Vector3d goal;
  Eigen::Quaterniond goal_q;
  double grasp_z = 0.0, grasp_phi = 0.0, seen_width = 0.06, tcp_over_bottom = 0.0, lift_obj_z0 = 0.0, lift_tcp_z0 = 0.0;

  void go(Phase next) {
    phase = next;
    timer = 0;
  }

  bool move(const SoftPickPlaceEnv& env, double dt) {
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

  void plan_grasp(const SoftPickPlaceEnv& env) {
    const Eigen::Vector3d c = env.object_centroid();
    const double bottom = env.object_bottom();
    const double h = env.object_extent(Eigen::Vector3d::UnitZ());
    // The pads' centre at the object's middle, the finger tips above the table.
    grasp_z = bottom + std::max(h / 2, 0.022) + offset.z();
    grasp_phi = grasp_yaw(env);
    // What vision sees: the object's width across the grasp.
    seen_width = env.object_extent(Eigen::Vector3d(std::cos(grasp_phi), std::sin(grasp_phi), 0.0));
    goal_q = Eigen::Quaterniond(tool_down(grasp_phi));
    goal = Eigen::Vector3d(c.x() + offset.x(), c.y() + offset.y(), grasp_z + 0.10);
  }

  void start_lift(const SoftPickPlaceEnv& env) {
    lift_obj_z0 = env.object_centroid().z();
    lift_tcp_z0 = env.tcp_pose().translation().z();
    goal.z() = grasp_z + 0.10;
    go(Phase::Lift);
  }
};

SoftScriptedExpert::SoftScriptedExpert(const SoftPickPlaceEnv& env, ExpertOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.opt = options;
  I.rng.seed(options.seed ^ 0x50F7B0D1ull);
  I.speed = uniform(I.rng, 0.17, 0.25);
  I.close_rate = uniform(I.rng, 0.0008, 0.0015);
  I.pause = std::round(uniform(I.rng, 3, 8));
  I.force = uniform(I.rng, 2.5, 3.5);
  I.offset = Eigen::Vector3d(uniform(I.rng, -0.003, 0.003), uniform(I.rng, -0.003, 0.003), uniform(I.rng, -0.003, 0.003));
  const Eigen::Isometry3d T = env.tcp_pose();
  I.p = T.translation();
  I.q = Eigen::Quaterniond(T.linear());
  I.width = env.gripper_width();
  I.plan_grasp(env);
}

SoftScriptedExpert::~SoftScriptedExpert() = default;
int SoftScriptedExpert::retries() const { return impl_->retries; }
std::string SoftScriptedExpert::phase() const { return phase_name(impl_->phase); }

Eigen::VectorXd SoftScriptedExpert::act(const SoftPickPlaceEnv& env) {
  Impl& I = *impl_;
  const double dt = env.dt();
  const double max_w = env.effector().action_space().high.back();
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
        // Close at the close rate until the first touch, then at a third of it: the force on a
        // soft body builds over millimetres of squeeze, and the fingers must not overshoot it.
        const bool both = f[0] >= I.force && f[1] >= I.force;
        const bool touching = std::max(f[0], f[1]) >= kContact;
        if (!both) I.width = std::max(0.0, I.width - (touching ? I.close_rate / 3 : I.close_rate));
        if (both && I.timer > 3) {
          I.start_lift(env);
        } else if (I.width < I.seen_width - 0.03 && !touching) {
          retry();  // closed past the object without feeling it: a missed grasp
        } else if (I.width <= 0.0 && I.timer > 30) {
          I.start_lift(env);  // fully closed: lift what there is and let the lift check decide
        }
      } else {
        const double target = std::max(0.0, I.seen_width - kBlindSqueeze);
        I.width = std::max(target, I.width - I.close_rate);
        if (I.width <= target && I.timer > 12 + I.pause) I.start_lift(env);
      }
      break;
    case Phase::Lift:
      if (I.move(env, dt) && I.timer > I.pause) {
        const double obj_rise = env.object_centroid().z() - I.lift_obj_z0;
        const double tcp_rise = env.tcp_pose().translation().z() - I.lift_tcp_z0;
        const bool held = f[0] >= kContact && f[1] >= kContact && obj_rise > 0.8 * tcp_rise;
        if (I.opt.touch && !held && I.retries < I.opt.max_retries) {
          retry();
          break;
        }
        const Eigen::Vector3d t = env.tcp_pose().translation(), c = env.object_centroid();
        I.tcp_over_bottom = t.z() - env.object_bottom();
        const std::array<double, 2> plate = env.plate_xy();
        I.goal = Eigen::Vector3d(plate[0] - (c.x() - t.x()) + uniform(I.rng, -0.008, 0.008),
                                 plate[1] - (c.y() - t.y()) + uniform(I.rng, -0.008, 0.008), I.p.z());
        I.go(Phase::Transport);
      }
      break;
    case Phase::Transport:
      if (I.opt.touch && std::max(f[0], f[1]) < kContact && I.retries < I.opt.max_retries) {
        retry();  // both pads lost the object: a drop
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
      I.width = std::min(max_w, I.width + 0.003);
      I.goal.z() = std::max(I.goal.z(), I.grasp_z + 0.08);
      if (I.move(env, dt) && I.width >= max_w) {
        I.offset = Eigen::Vector3d(uniform(I.rng, -0.003, 0.003), uniform(I.rng, -0.003, 0.003), uniform(I.rng, -0.003, 0.003));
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
