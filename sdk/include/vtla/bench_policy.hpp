#pragma once
// A learned policy as a benchmark Controller (docs/sim.md, "Learned policies"): every replanning
// step the task's observation (cameras, tactile forces, state, prompt) becomes the policy's
// Observation, act() predicts a chunk, and the first `execute_horizon` actions of it run before the
// next replan. Built with VTLA_WITH_SIM.
//
//   auto policy = std::make_shared<Policy>(Policy::from_config("configs/variants/omnivtla.yaml", reg, o));
//   bench::PolicyController c(policy, {/*execute_horizon=*/5});
//   bench::EpisodeMetrics m = bench::run_episode(*env, c, "can", seed, cell);
//
// Chunks are relative to the state they were predicted from (openpi's delta actions, or each step
// to the previous one: the effector's `relative_to`); the environment decodes every action from
// the state it is in. So each chunk is decoded once into absolute targets (act()'s commands) and
// each executed target is encoded back (EndEffector::encode_action) against the measured state:
// the raw, un-normalised action env.step decodes into that same target.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vtla/bench.hpp"
#include "vtla/core/types.hpp"
#include "vtla/export.hpp"

namespace vtla {
class Policy;
}

namespace vtla::bench {

struct VTLA_API PolicyControllerOptions {
  // Actions executed from each chunk before replanning; 0 = the whole chunk (LeRobot's pi0 default,
  // n_action_steps = chunk_size). openpi's examples replan sooner (LIBERO: 5 of 50, DROID: 8).
  int execute_horizon = 0;
  int flow_steps = 0;  // flow/diffusion steps per chunk; 0 = the head's default
  // Noise seed; each chunk's noise is seeded from (seed, the episode seed, the replan index).
  uint64_t seed = 0;
};

// Converts one task observation into the policy's (batch 1). Keys are mapped by name:
// images/<camera> from the task's cameras (base, wrist), tactile/<group> from the task's
// `tactile_group` forces (the layout's pad order), state from the effector's encoding. An Error
// names the key the task cannot feed and what the task has (another camera, another tactile group,
// a taxel count, image size or state width that differs, an environment built without rendering).
VTLA_API Observation policy_observation(const Policy& policy, const TaskObservation& obs, const TaskConfig& task);
// Checks before an episode that the policy can drive the environment: the action and state widths
// match the environment's effector, and every observation key can be fed. Error naming the task
// file, the policy's key or width and the task's.
VTLA_API void check_policy_fits(const Policy& policy, TaskEnv& env);

class VTLA_API PolicyController : public Controller {
 public:
  explicit PolicyController(std::shared_ptr<Policy> policy, PolicyControllerOptions options = {});
  ~PolicyController() override;

  void reset(TaskEnv& env, uint64_t seed) override;  // check_policy_fits, then an empty queue
  Eigen::VectorXd act(TaskEnv& env) override;

  int replans() const { return replans_; }  // policy calls (chunks predicted) this episode
  int execute_horizon() const;              // the effective k (the chunk length when 0 was asked)
  const Policy& policy() const { return *policy_; }

 private:
  std::shared_ptr<Policy> policy_;
  PolicyControllerOptions options_;
  uint64_t episode_seed_ = 0;
  int replans_ = 0;
  std::vector<EffectorCommand> queue_;  // the current chunk's targets still to execute
  size_t next_ = 0;
};

}  // namespace vtla::bench
