#pragma once
// Episodes over a worker pool (docs/tasks.md, "Worker pool"): N threads, each with its own
// environment (its own MuJoCo scene and, when rendering, its own renderer and EGL context) and its
// own controller, run the planned episodes; results come back on the calling thread in plan order.
// Every episode depends only on its plan entry (the environment rebuilds its scene at reset), so
// the results equal a sequential run's whatever the number of workers. An episode that throws is
// a recorded failure ("error: ...") and its worker rebuilds its environment and controller; a
// diverged one is the environment's failure. Only setting a worker up (make_env, make_controller)
// or writing its outputs (EpisodeRecorder) can fail the run: the first such error is rethrown
// after the workers stop. Built with VTLA_WITH_SIM.
//
//   tasks::PoolSpec spec;
//   spec.workers = 2;
//   spec.make_env = [&](int) { return tasks::make_env(task, effector, false); };
//   spec.make_controller = [&](int) { return tasks::make_expert({true}); };
//   tasks::run_pool(plan, spec, [&](tasks::EpisodeResult& r) { rows.push_back(r.metrics); return true; });
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "vtla/tasks/task.hpp"
#include "vtla/export.hpp"

namespace vtla::tasks {

// Per-episode extras on the worker thread (video frames, trajectory plots): step() after every
// executed step, finish() once the episode is over (write files there). finish() is skipped for an
// episode that threw. An error from make_recorder or finish() (an output that cannot be written)
// ends the run like a setup error: it is not the policy's failure.
class VTLA_API EpisodeRecorder {
 public:
  virtual ~EpisodeRecorder();
  virtual void step(TaskEnv& env, const Eigen::VectorXd& action) = 0;
  virtual void finish(TaskEnv& env, const eval::EpisodeMetrics& metrics) = 0;
};

struct VTLA_API PoolSpec {
  int workers = 1;
  // Called once per worker on its thread (and again after an episode threw); `worker` is 0..N-1.
  std::function<std::unique_ptr<TaskEnv>(int worker)> make_env;
  std::function<std::unique_ptr<Controller>(int worker)> make_controller;
  // Optional, per episode on the worker thread; may return null (no extras for that episode).
  std::function<std::unique_ptr<EpisodeRecorder>(const EpisodePlan&)> make_recorder;
  bool record = false;  // fill EpisodeResult::episode with every step (the episode format)
  // At most this many finished episodes wait for delivery ahead of the next in plan order (bounds
  // memory when recording); 0 = 2 x workers.
  int lookahead = 0;
};

struct VTLA_API EpisodeResult {
  EpisodePlan plan;
  eval::EpisodeMetrics metrics;          // metrics.episode = plan.index
  std::optional<Episode> episode;  // with spec.record
  int worker = 0;
};

// Runs the plan; `on_result` is called on the calling thread for each episode in plan order.
// Returning false stops the run: no further episodes are started, those running are finished and
// dropped. Returns the number of episodes delivered.
VTLA_API size_t run_pool(const std::vector<EpisodePlan>& plan, const PoolSpec& spec,
                         const std::function<bool(EpisodeResult&)>& on_result);

// Every episode's metrics in plan order (the common case).
VTLA_API std::vector<eval::EpisodeMetrics> run_pool(const std::vector<EpisodePlan>& plan, const PoolSpec& spec);

}  // namespace vtla::tasks
