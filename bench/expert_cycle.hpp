#pragma once
// The plugin registry and a task environment driven by its scripted expert over a fixed 64-episode plan (training
// objects, seed 1), the episode restarted on demand: what bench_tasks and bench_sim step through.
#include <memory>
#include <vector>

#include "vtla/core/registry.hpp"
#include "vtla/tasks/task.hpp"

namespace vtla::bench {

// Every plugin on the default search path, loaded once per program.
inline PluginRegistry& registry() {
  static PluginRegistry* r = [] {
    auto* reg = new PluginRegistry();
    reg->load_default();
    return reg;
  }();
  return *r;
}

struct ExpertCycle {
  ExpertCycle(const tasks::TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render)
      : env(tasks::make_env(task, std::move(effector), render)),
        expert(tasks::make_expert({true, 0, 3})),
        plan(tasks::plan_episodes(task, task.object_names(false), 64, 1)) {
    start();
  }
  // The next episode of the plan (reset env and expert).
  void start() {
    const auto& p = plan[next++ % plan.size()];
    env->reset(p.object, p.seed, p.cell);
    expert->reset(*env, p.seed);
  }

  std::unique_ptr<tasks::TaskEnv> env;
  std::unique_ptr<tasks::Controller> expert;
  std::vector<tasks::EpisodePlan> plan;
  size_t next = 0;
};

}  // namespace vtla::bench
