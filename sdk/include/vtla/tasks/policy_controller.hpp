#pragma once
// A learned policy as a task Controller (docs/tasks.md, "Learned policies"): every replanning step
// the task's observation (cameras, tactile forces, state, prompt) becomes the policy's Observation,
// act() predicts a chunk, and the first `execute_horizon` steps of it run before the next replan.
// Built with VTLA_WITH_SIM.
//
//   auto policy = std::make_shared<Policy>(Policy::from_config("configs/variants/omnivtla.yaml", reg, o));
//   tasks::PolicyController c(policy, {/*execute_horizon=*/5});
//   eval::EpisodeMetrics m = tasks::run_episode(*env, c, "can", seed, cell);
//
// The environment executes the policy's decoded commands as they are: Policy::act decodes a chunk
// once from the state it was predicted in, IK included (seeded with that state's joints, then with
// each step's solution, so the chunk's joint targets stay on one IK branch), and each control step
// hands the environment that step's command. Replanning decodes the next chunk from the state
// measured then, so no command outlives its chunk. Each step's action is also encoded back against
// the measured state (EndEffector::encode_action, no IK), for the episode record and the metrics.
// check_policy_fits makes sure the policy's effector and the task's agree on what an action means.
// A policy with an observation history of T steps (Policy::history(), Diffusion Policy: 2) gets the
// T most recent control steps' observations at each replan: the controller also observes at the
// T-1 steps before one; at the start of an episode the first observation stands in for the steps
// before it, as training pads them.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "vtla/tasks/task.hpp"
#include "vtla/core/types.hpp"
#include "vtla/export.hpp"

namespace vtla {
class Policy;
}

namespace vtla::tasks {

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
// `tactile_group` raw forces (the layout's pad order; the policy hands each encoder the form it
// reads), state from the effector's encoding. An Error names the key the task cannot feed and what
// the task has (another camera, another tactile group, a taxel count, image size or state width
// that differs, an environment built without rendering).
VTLA_API Observation policy_observation(const Policy& policy, const TaskObservation& obs, const TaskConfig& task);
// Checks before an episode that the policy can drive the environment: the action and state widths
// match the environment's effector; both effectors are the same plugin type with the same decoding
// parameters (EndEffector::decoding_config: frames, state, relative_to, workspace), the same arm and
// effector joints and the same TCP pose at the measured state (the same kinematics); and every
// observation key can be fed. Error naming the task file, the key or width and both values.
VTLA_API void check_policy_fits(const Policy& policy, TaskEnv& env);

class VTLA_API PolicyController : public Controller {
 public:
  explicit PolicyController(std::shared_ptr<Policy> policy, PolicyControllerOptions options = {});
  ~PolicyController() override;

  void reset(TaskEnv& env, uint64_t seed) override;  // check_policy_fits, then an empty queue
  // This step's command from the current chunk (replanning once the chunk's first k commands are
  // spent) and its action re-encoded against the measured state. A command without IK joint targets
  // (the policy's effector configured with solve_ik: false) is not handed on: the environment then
  // decodes the action itself.
  ControlStep act(TaskEnv& env) override;

  int replans() const { return replans_; }  // policy calls (chunks predicted) this episode
  // Observations taken this episode: one per replan, plus, with a history of T steps, the T-1 steps
  // before each replan after the first.
  int observations() const { return observations_; }
  int execute_horizon() const;              // the effective k (the chunk length when 0 was asked)
  const Policy& policy() const { return *policy_; }

 private:
  std::shared_ptr<Policy> policy_;
  PolicyControllerOptions options_;
  uint64_t episode_seed_ = 0;
  int replans_ = 0;
  int observations_ = 0;
  std::vector<EffectorCommand> queue_;  // the current chunk's first k commands
  size_t next_ = 0;
  std::vector<Observation> history_;  // the latest observed steps, oldest first (history > 1 only)
};

}  // namespace vtla::tasks
