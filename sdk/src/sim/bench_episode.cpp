// One expert episode: reset, expert actions until done, the trajectory for the metrics, and
// (optionally) every step's observation and action recorded in the episode format.
#include <cmath>

#include "vtla/bench.hpp"
#include "vtla/core/error.hpp"

namespace vtla::bench {

namespace {

// Appends one observation/action pair to the episode's flat buffers.
void record_step(Episode& ep, const TaskObservation& o, const Eigen::VectorXd& action) {
  if (!o.base_rgb.empty()) {
    ep.base_rgb.data.insert(ep.base_rgb.data.end(), o.base_rgb.begin(), o.base_rgb.end());
    ep.wrist_rgb.data.insert(ep.wrist_rgb.data.end(), o.wrist_rgb.begin(), o.wrist_rgb.end());
  }
  FloatArray& t = ep.tactile["gripper"];
  for (const auto& pad : o.tactile.pads)
    for (const auto& f : pad) {
      t.data.push_back(static_cast<float>(f.fx));
      t.data.push_back(static_cast<float>(f.fy));
      t.data.push_back(static_cast<float>(f.fz));
    }
  for (Eigen::Index i = 0; i < o.state.size(); ++i) ep.state.data.push_back(static_cast<float>(o.state[i]));
  for (Eigen::Index i = 0; i < action.size(); ++i) ep.actions.data.push_back(static_cast<float>(action[i]));
}

}  // namespace

EpisodeMetrics run_expert_episode(PickPlaceEnv& env, const std::string& object, uint64_t seed, int cell,
                                  const ExpertOptions& expert_options, Episode* record) {
  EpisodeMetrics m;
  m.object = object;
  Trajectory traj;
  traj.dt = 1.0 / env.task().control_hz;
  env.reset(object, seed, cell);
  ExpertOptions eo = expert_options;
  eo.seed = seed;
  ScriptedExpert expert(env, eo);
  int64_t taxels = 0, sdim = 0, adim = 0, w = 0, h = 0;
  while (!env.done()) {
    const Eigen::VectorXd a = expert.act(env);
    if (record) {
      const TaskObservation o = env.observe();
      record_step(*record, o, a);
      taxels = 0;
      for (const auto& pad : o.tactile.pads) taxels += static_cast<int64_t>(pad.size());
      sdim = o.state.size();
      adim = a.size();
      w = o.width, h = o.height;
    }
    env.step(a);
    const Eigen::Vector3d p = env.tcp_pose().translation();
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z())) break;
    traj.eef_pos.push_back({p.x(), p.y(), p.z()});
    traj.gripper_action.push_back(a[a.size() - 1]);
    traj.gripper_width.push_back(env.gripper_width());
  }
  m.retries = expert.retries();
  m.success = env.success();
  m.completion_steps = env.success() ? env.success_step() : env.steps();
  m.failure = env.success() ? "" : (env.failure().empty() ? "timeout after " + std::to_string(env.steps()) + " steps" : env.failure());
  fill_trajectory_metrics(traj, m);
  if (record) {
    const int64_t T = static_cast<int64_t>(record->actions.data.size()) / std::max<int64_t>(adim, 1);
    record->actions.shape = {T, adim};
    record->state.shape = {T, sdim};
    record->tactile["gripper"].shape = {T, taxels, 3};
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

}  // namespace vtla::bench
