#pragma once
// A learned policy driving a task episode through vtla::ControlLoop (vtla/serve/control_loop.hpp):
// the Controller behind `vtla rollout --control-loop`. Each act() is one control tick, paced in
// wall-clock real time at the task's control rate, while the next chunk is predicted on the loop's
// worker thread (async or sync, threshold, ensembling, watchdog: ControlLoopOptions). run_episode
// executes the returned command, so episodes end, record and score as with PolicyController; the
// difference is what a deployment sees: inference latency costs ticks (stale steps dropped, held
// commands when a chunk is late). Built with VTLA_WITH_SIM.
//
//   tasks::LoopControllerOptions o;
//   o.loop.mode = InferenceMode::Async;
//   tasks::LoopController c(policy, o);
//   eval::EpisodeMetrics m = tasks::run_episode(*env, c, "can", seed, cell);
//   std::cout << c.stats().summary();
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>

#include "vtla/export.hpp"
#include "vtla/serve/control_loop.hpp"
#include "vtla/tasks/task.hpp"
#include "vtla/tasks/task_robot.hpp"

namespace vtla::tasks {

struct VTLA_API LoopControllerOptions {
  // rate_hz is replaced by the task's control_hz and history by the policy's at every reset.
  ControlLoopOptions loop;
  int flow_steps = 0;  // flow/diffusion steps per chunk; 0 = the head's default
  uint64_t seed = 0;   // noise seed, mixed with the episode seed and the chunk index
  // Called with an episode's statistics once it is over (at the next reset, or when the controller
  // is destroyed), on the thread that runs the episode.
  std::function<void(const ControlStats&)> on_episode;
};

class VTLA_API LoopController : public Controller {
 public:
  LoopController(std::shared_ptr<Policy> policy, LoopControllerOptions options = {});
  ~LoopController() override;

  // check_policy_fits, then ControlLoop::start: the first chunk is predicted before the clock starts.
  void reset(TaskEnv& env, uint64_t seed) override;
  // One paced tick: its command (as the environment executes it) and the action re-encoded against
  // the measured state (for the episode record and the metrics).
  ControlStep act(TaskEnv& env) override;

  const ControlStats& stats() const;  // the current episode's so far
  const Policy& policy() const { return *policy_; }

 private:
  void flush();
  std::shared_ptr<Policy> policy_;
  LoopControllerOptions options_;
  std::unique_ptr<ControlLoop> loop_;
  std::optional<TaskRobot> robot_;
  bool running_ = false;
};

}  // namespace vtla::tasks
