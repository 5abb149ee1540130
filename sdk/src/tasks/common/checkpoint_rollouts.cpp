// Seeded rollouts of a saved policy (vtla/tasks/checkpoint_rollouts.hpp).
#include "vtla/tasks/checkpoint_rollouts.hpp"

#include <algorithm>
#include <cstdlib>
#include <memory>

#include "vtla/core/error.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/policy/threading.hpp"
#include "vtla/tasks/policy_controller.hpp"
#include "vtla/tasks/pool.hpp"
#include "vtla/tasks/task.hpp"

namespace vtla::tasks {

std::vector<eval::EpisodeMetrics> rollout_checkpoint(const std::string& checkpoint, const RolloutSpec& spec,
                                                     PluginRegistry& registry) {
  if (spec.episodes < 1) throw Error("rollouts of " + checkpoint, "episodes must be >= 1, got " + std::to_string(spec.episodes));
  // llvmpipe raster threads cost more than they give on small frames (as `vtla rollout` sets it).
  setenv("LP_NUM_THREADS", "1", /*overwrite=*/0);
  TaskConfig task = TaskConfig::load(find_task(spec.task));
  if (spec.max_steps > 0) task.max_steps = spec.max_steps;
  const std::vector<std::string> objects = spec.objects.empty() ? task.object_names(false) : spec.objects;
  const int workers = std::max(1, std::min(spec.workers, spec.episodes));
  std::vector<std::shared_ptr<Policy>> policies;
  for (int w = 0; w < workers; ++w) policies.push_back(std::make_shared<Policy>(Policy::load(checkpoint, registry)));
  for (const auto& k : policies[0]->observation_keys())
    if (k.key.rfind("images/", 0) == 0 && k.shape.size() == 3)
      task.image_width = task.image_height = static_cast<int>(k.shape[0]);  // render what the policy reads
  const ThreadingInfo before = threading_info();
  set_threads(std::max(1, spec.threads));
  const auto effector = make_effector(task, registry);
  const auto plan = plan_episodes(task, objects, spec.episodes, spec.seed);
  PoolSpec pool;
  pool.workers = workers;
  pool.make_env = [&](int) { return make_env(task, effector, /*render=*/true); };
  const PolicyControllerOptions pco{spec.execute_horizon, spec.flow_steps, spec.seed};
  pool.make_controller = [&](int w) -> std::unique_ptr<Controller> {
    return std::make_unique<PolicyController>(policies[static_cast<size_t>(w)], pco);
  };
  std::vector<eval::EpisodeMetrics> rows;
  try {
    rows = run_pool(plan, pool);
  } catch (const Error& e) {
    set_threads(before.intra_op);
    throw e.with_context("rollouts of " + checkpoint + " on " + task.name);
  }
  set_threads(before.intra_op);
  return rows;
}

double success_rate(const std::vector<eval::EpisodeMetrics>& rows) {
  if (rows.empty()) return 0;
  size_t ok = 0;
  for (const auto& r : rows) ok += r.success ? 1 : 0;
  return static_cast<double>(ok) / static_cast<double>(rows.size());
}

}  // namespace vtla::tasks
