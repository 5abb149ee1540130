// A learned policy driving task episodes through the real-time control loop
// (vtla/tasks/loop_controller.hpp).
#include "vtla/tasks/loop_controller.hpp"

#include "vtla/core/end_effector.hpp"
#include "vtla/core/error.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/tasks/policy_controller.hpp"

namespace vtla::tasks {

LoopController::LoopController(std::shared_ptr<Policy> policy, LoopControllerOptions options)
    : policy_(std::move(policy)), options_(std::move(options)) {
  if (!policy_) throw Error("loop controller", "no policy");
  if (options_.loop.execute_horizon < 0 || options_.loop.execute_horizon > policy_->horizon())
    throw Error("loop controller", "execute horizon " + std::to_string(options_.loop.execute_horizon) + " outside 0.." +
                                       std::to_string(policy_->horizon()) + " (the policy's chunk length; 0 = all of it)");
  policy_->train(false);
}

LoopController::~LoopController() {
  try {
    flush();
  } catch (...) {
  }
}

void LoopController::flush() {
  if (!running_) return;
  running_ = false;
  const ControlStats s = loop_->finish();
  if (options_.on_episode) options_.on_episode(s);
}

const ControlStats& LoopController::stats() const {
  static const ControlStats none;
  return loop_ ? loop_->stats() : none;
}

void LoopController::reset(TaskEnv& env, uint64_t seed) {
  flush();
  check_policy_fits(*policy_, env);
  ControlLoopOptions o = options_.loop;
  o.rate_hz = env.task().control_hz;
  o.history = static_cast<int>(policy_->history());
  if (!loop_ || loop_->options().rate_hz != o.rate_hz || loop_->options().history != o.history) {
    loop_.reset();
    loop_ = std::make_unique<ControlLoop>(policy_predictor(policy_, {options_.flow_steps, options_.seed}), o);
  }
  robot_.emplace(env, *policy_);
  loop_->start(*robot_, seed);
  running_ = true;
}

ControlStep LoopController::act(TaskEnv& env) {
  if (!running_ || &robot_->env() != &env) throw Error("loop controller", "act() before reset() on this environment");
  const EffectorCommand cmd = loop_->tick(*robot_);
  ControlStep step;
  // What the task's effector would decode into this command from where the robot is now.
  step.action = env.effector().encode_action(cmd, env.robot_state());
  if (cmd.arm_q.size() == env.effector().arm_chain().dof()) step.command = cmd;
  return step;
}

}  // namespace vtla::tasks
