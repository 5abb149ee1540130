#pragma once
// The skeleton every scripted expert is written on (internal to libvtla): a phase clock, a
// Cartesian tool target that moves toward a goal at a capped speed, the gripper's opening and
// closing by a rate, and the effector action for the commanded target. The experts differ in
// their phases and what they check; the motion is this one.
#include <algorithm>
#include <string>

#include <Eigen/Geometry>

#include "vtla/core/end_effector.hpp"
#include "vtla/tasks/task.hpp"

namespace vtla::tasks::detail {

// A phase machine's state: the phase and the control steps spent in it. Phase is an enum class
// whose values index `names` (one name per value, in order).
template <class Phase>
class PhaseClock {
 public:
  PhaseClock(Phase start, const char* const* names) : phase(start), names_(names) {}
  void go(Phase next) {
    phase = next;
    timer = 0;
  }
  void tick() { ++timer; }
  std::string name() const { return names_[static_cast<int>(phase)]; }

  Phase phase;
  int timer = 0;

 private:
  const char* const* names_;
};

// The commanded tool pose (p, q) and where it is going (goal, goal_q).
struct ToolTarget {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), goal = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity(), goal_q = Eigen::Quaterniond::Identity();

  // Starts at the measured tool pose.
  void start_at(const Eigen::Isometry3d& tcp) {
    p = tcp.translation();
    q = Eigen::Quaterniond(tcp.linear());
  }

  // One control step toward the goal at a speed capped by `speed` and slowed near it
  // (v = min(speed, 0.02 + 3 d) m/s), turning at 1.5 rad/s. True once the command is at the goal
  // and the measured tool has followed within `tolerance` (or the phase is older than 45 steps:
  // a tool blocked by contact still moves on).
  bool move(const Eigen::Vector3d& tcp, double dt, double speed, int phase_steps, double tolerance = 0.006) {
    const Eigen::Vector3d d = goal - p;
    const double dist = d.norm();
    const double v = std::min(speed, 0.02 + 3.0 * dist);
    p += dist > v * dt ? Eigen::Vector3d(d * (v * dt / dist)) : d;
    const double ang = q.angularDistance(goal_q);
    const double rate = 1.5 * dt;
    q = ang > rate ? q.slerp(rate / ang, goal_q) : goal_q;
    const double err = (tcp - p).norm();
    return (goal - p).norm() < 1e-6 && q.angularDistance(goal_q) < 1e-6 && (err < tolerance || phase_steps > 45);
  }

  // The commanded tool pose as an effector command (the effector part left for the caller).
  EffectorCommand command() const {
    EffectorCommand cmd;
    cmd.tool_pose = Eigen::Isometry3d::Identity();
    cmd.tool_pose.linear() = q.normalized().toRotationMatrix();
    cmd.tool_pose.translation() = p;
    return cmd;
  }
};

// A gripper opening moved by a rate per step: open toward `max_width`, close toward `target`.
inline double open_by(double width, double rate, double max_width) { return std::min(max_width, width + rate); }
inline double close_by(double width, double rate, double target) { return std::max(target, width - rate); }

// The action the environment's effector decodes into `cmd` from the measured state.
inline Eigen::VectorXd action_for(const TaskEnv& env, const EffectorCommand& cmd) {
  return env.effector().encode_action(cmd, env.robot_state());
}

// The parallel gripper's action for the target and an opening.
inline Eigen::VectorXd gripper_action(const TaskEnv& env, const ToolTarget& target, double width) {
  EffectorCommand cmd = target.command();
  cmd.gripper_width = width;
  return action_for(env, cmd);
}

}  // namespace vtla::tasks::detail
