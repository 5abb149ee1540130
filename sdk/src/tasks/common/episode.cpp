// One episode: reset, the controller's actions until done, the trajectory for the metrics, and
// (optionally) every step's observation and action recorded in the episode format.
#include <cmath>

#include "vtla/tasks/task.hpp"
#include "vtla/core/error.hpp"

namespace vtla::tasks {

namespace {

// Appends one observation/action pair (and the measured joints: re-basing chunks needs them) to
// the episode's flat buffers.
void record_step(Episode& ep, const std::string& group, const TaskObservation& o, const RobotState& q,
                 const Eigen::VectorXd& action) {
  if (!o.base_rgb.empty()) {
    ep.base_rgb.data.insert(ep.base_rgb.data.end(), o.base_rgb.begin(), o.base_rgb.end());
    ep.wrist_rgb.data.insert(ep.wrist_rgb.data.end(), o.wrist_rgb.begin(), o.wrist_rgb.end());
  }
  FloatArray& t = ep.tactile[group];
  for (const auto& pad : o.tactile.pads)
    for (const auto& f : pad) {
      t.data.push_back(static_cast<float>(f.fx));
      t.data.push_back(static_cast<float>(f.fy));
      t.data.push_back(static_cast<float>(f.fz));
    }
  for (Eigen::Index i = 0; i < o.state.size(); ++i) ep.state.data.push_back(static_cast<float>(o.state[i]));
  for (Eigen::Index i = 0; i < q.arm_q.size(); ++i) ep.robot_q.data.push_back(static_cast<float>(q.arm_q[i]));
  for (Eigen::Index i = 0; i < q.effector_q.size(); ++i) ep.robot_q.data.push_back(static_cast<float>(q.effector_q[i]));
  for (Eigen::Index i = 0; i < action.size(); ++i) ep.actions.data.push_back(static_cast<float>(action[i]));
}

}  // namespace

eval::EpisodeMetrics run_episode(TaskEnv& env, Controller& controller, const std::string& object, uint64_t seed, int cell,
                           Episode* record, const std::function<void(TaskEnv&, const Eigen::VectorXd&)>& on_step) {
  eval::EpisodeMetrics m;
  m.object = object;
  eval::Trajectory traj;
  traj.dt = env.dt();
  env.reset(object, seed, cell);
  controller.reset(env, seed);
  const std::string& group = env.task().tactile_group;
  int64_t taxels = 0, sdim = 0, qdim = 0, adim = 0, w = 0, h = 0;
  while (!env.done()) {
    const ControlStep s = controller.act(env);
    const Eigen::VectorXd& a = s.action;
    if (record) {
      const TaskObservation o = env.observe();
      const RobotState q = env.robot_state();
      record_step(*record, group, o, q, a);
      qdim = q.arm_q.size() + q.effector_q.size();
      taxels = 0;
      for (const auto& pad : o.tactile.pads) taxels += static_cast<int64_t>(pad.size());
      sdim = o.state.size();
      adim = a.size();
      w = o.width, h = o.height;
    }
    if (s.command) env.step(*s.command);  // decoded once by the controller
    else env.step(a);
    if (on_step) on_step(env, a);
    const Eigen::Vector3d p = env.tcp_pose().translation();
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) break;
    traj.eef_pos.push_back({p.x(), p.y(), p.z()});
    // The effector columns after the 9 pose columns: a gripper's width, a hand's joints (mean).
    traj.gripper_action.push_back(a.size() > 9 ? a.tail(a.size() - 9).mean() : 0.0);
    traj.gripper_width.push_back(env.gripper_width());
  }
  m.retries = controller.retries();
  m.success = env.success();
  m.completion_steps = env.success() ? env.success_step() : env.steps();
  m.failure = env.success() ? "" : (env.failure().empty() ? "timeout after " + std::to_string(env.steps()) + " steps" : env.failure());
  eval::fill_trajectory_metrics(traj, m);
  if (record) {
    const int64_t T = static_cast<int64_t>(record->actions.data.size()) / std::max<int64_t>(adim, 1);
    record->actions.shape = {T, adim};
    record->state.shape = {T, sdim};
    record->robot_q.shape = {T, qdim};
    record->tactile[group].shape = {T, taxels, 3};
    if (!record->base_rgb.data.empty()) {
      record->base_rgb.shape = {T, h, w, 3};
      record->wrist_rgb.shape = {T, h, w, 3};
    }
    record->attrs.prompt = env.prompt();
    record->attrs.task = env.task().name;
    record->attrs.object = object;
    record->attrs.success = m.success;
    record->attrs.fps = env.task().control_hz;
  }
  return m;
}

eval::EpisodeMetrics run_expert_episode(TaskEnv& env, const std::string& object, uint64_t seed, int cell, const ExpertOptions& expert,
                                  Episode* record) {
  const std::unique_ptr<Controller> c = make_expert(expert);
  return run_episode(env, *c, object, seed, cell, record);
}

}  // namespace vtla::tasks
