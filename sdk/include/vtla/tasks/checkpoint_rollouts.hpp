#pragma once
// Seeded benchmark rollouts of a saved policy (a training checkpoint): what `vtla train
// --eval-task` runs every --eval-every steps. The same plan, controller and metrics as
// `vtla rollout --policy DIR` with its defaults, without media.
//
//   tasks::RolloutSpec spec;
//   spec.task = "pick_place_gripper";
//   spec.episodes = 16;
//   auto rows = tasks::rollout_checkpoint("run/checkpoints/last", spec, registry);
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/eval/metrics.hpp"
#include "vtla/export.hpp"

namespace vtla {
class PluginRegistry;
}

namespace vtla::tasks {

struct VTLA_API RolloutSpec {
  std::string task = "pick_place_gripper";  // name (configs/tasks/<name>.yaml) or file
  std::vector<std::string> objects;         // empty = the task's training objects
  int episodes = 16;
  uint64_t seed = 0;                        // the episode plan's and the policy noise's
  int workers = 1;                          // environments (one policy copy each)
  int threads = 1;                          // LibTorch threads while rolling out (restored after)
  int execute_horizon = 0;                  // 0 = the whole chunk
  int flow_steps = 0;                       // 0 = the head's
  int max_steps = 0;                        // 0 = the task's episode limit
};

// Loads the checkpoint once per worker and runs the plan; rows in plan order. Errors name the task
// and the checkpoint when the policy cannot drive the task (keys, shapes, effector).
VTLA_API std::vector<eval::EpisodeMetrics> rollout_checkpoint(const std::string& checkpoint, const RolloutSpec& spec,
                                                              PluginRegistry& registry);

// The fraction of successful rows (0 when empty).
VTLA_API double success_rate(const std::vector<eval::EpisodeMetrics>& rows);

}  // namespace vtla::tasks
