// A learned policy driving a benchmark environment (bench_policy.hpp): observation mapping by key
// name, chunk prediction, and execution of the first k targets re-encoded against the measured state.
#include "vtla/bench_policy.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <cstring>

#include "vtla/core/error.hpp"
#include "vtla/policy.hpp"

namespace vtla::bench {

namespace {

std::string shape_text(const std::vector<int64_t>& s) {
  std::string out = "[";
  for (size_t i = 0; i < s.size(); ++i) out += (i ? "," : "") + std::to_string(s[i]);
  return out + "]";
}

// What the task offers, for error messages.
std::string task_keys(const TaskConfig& task) {
  return "images/base, images/wrist, tactile/" + task.tactile_group + ", state";
}

torch::Tensor image_tensor(const ObservationKey& key, const std::vector<uint8_t>& rgb, const TaskObservation& obs,
                           const TaskConfig& task) {
  if (rgb.empty())
    throw Error(task.source, "policy observation '" + key.key +
                                 "': the environment renders no camera images (built without rendering; camera policies need EGL)");
  const std::vector<int64_t> have{obs.height, obs.width, 3};
  if (key.shape != have)
    throw Error(task.source, "policy observation '" + key.key + "' is " + shape_text(key.shape) + " but the task renders " +
                                 shape_text(have) + " (set the task's image_size to the policy's)");
  torch::Tensor t = torch::empty({1, obs.height, obs.width, 3}, torch::kUInt8);
  std::memcpy(t.data_ptr<uint8_t>(), rgb.data(), rgb.size());
  return t;
}

torch::Tensor tactile_tensor(const ObservationKey& key, const TaskObservation& obs, const TaskConfig& task) {
  const std::string group = key.key.substr(std::strlen("tactile/"));
  if (group != task.tactile_group)
    throw Error(task.source, "policy observation '" + key.key + "': task " + task.name + " has tactile group '" +
                                 task.tactile_group + "' (a policy for another effector? the task feeds: " + task_keys(task) + ")");
  int64_t n = 0;
  for (const auto& pad : obs.tactile.pads) n += static_cast<int64_t>(pad.size());
  if (key.shape.size() != 2 || key.shape[0] != n || key.shape[1] != 3)
    throw Error(task.source, "policy observation '" + key.key + "' is " + shape_text(key.shape) + " but the task's layout has " +
                                 std::to_string(n) + " taxels ([" + std::to_string(n) + ",3])");
  torch::Tensor t = torch::empty({1, n, 3}, torch::kFloat32);
  float* p = t.data_ptr<float>();
  for (const auto& pad : obs.tactile.pads)
    for (const auto& f : pad) {
      *p++ = static_cast<float>(f.fx);
      *p++ = static_cast<float>(f.fy);
      *p++ = static_cast<float>(f.fz);
    }
  return t;
}

torch::Tensor state_tensor(const ObservationKey& key, const TaskObservation& obs, const TaskConfig& task) {
  const int64_t s = obs.state.size();
  if (key.shape.size() != 1 || key.shape[0] != s)
    throw Error(task.source, "policy observation 'state' is " + shape_text(key.shape) + " but the task's effector encodes [" +
                                 std::to_string(s) + "]");
  torch::Tensor t = torch::empty({1, s}, torch::kFloat32);
  float* p = t.data_ptr<float>();
  for (int64_t i = 0; i < s; ++i) p[i] = static_cast<float>(obs.state[i]);
  return t;
}

}  // namespace

Observation policy_observation(const Policy& policy, const TaskObservation& obs, const TaskConfig& task) {
  Observation out;
  for (const ObservationKey& key : policy.observation_keys()) {
    if (key.key == "images/base") out.images[key.key] = image_tensor(key, obs.base_rgb, obs, task);
    else if (key.key == "images/wrist") out.images[key.key] = image_tensor(key, obs.wrist_rgb, obs, task);
    else if (key.key.rfind("tactile/", 0) == 0) out.tactile[key.key] = tactile_tensor(key, obs, task);
    else if (key.key == "state") out.state = state_tensor(key, obs, task);
    else
      throw Error(task.source, "policy observation '" + key.key + "' " + shape_text(key.shape) + ": task " + task.name +
                                   " cannot feed it (it feeds: " + task_keys(task) + ")");
  }
  out.prompt = {obs.prompt};
  return out;
}

void check_policy_fits(const Policy& policy, TaskEnv& env) {
  const TaskConfig& task = env.task();
  const int64_t a = env.effector().action_space().dim, s = env.effector().state_dim();
  if (policy.action_dim() != a)
    throw Error(task.source, "the policy acts in " + std::to_string(policy.action_dim()) + "-D but task " + task.name +
                                 "'s effector takes " + std::to_string(a) + "-D actions (a policy for another effector?)");
  if (policy.state_dim() != s)
    throw Error(task.source, "the policy reads a " + std::to_string(policy.state_dim()) + "-D state but task " + task.name +
                                 "'s effector encodes " + std::to_string(s) + "-D");
  policy_observation(policy, env.observe(), task);  // every key fed, shapes checked
}

PolicyController::PolicyController(std::shared_ptr<Policy> policy, PolicyControllerOptions options)
    : policy_(std::move(policy)), options_(options) {
  if (!policy_) throw Error("policy controller", "no policy");
  if (options_.execute_horizon < 0 || options_.execute_horizon > policy_->horizon())
    throw Error("policy controller", "execute horizon " + std::to_string(options_.execute_horizon) + " outside 0.." +
                                         std::to_string(policy_->horizon()) + " (the policy's chunk length; 0 = all of it)");
  policy_->train(false);
}

PolicyController::~PolicyController() = default;

int PolicyController::execute_horizon() const {
  return options_.execute_horizon > 0 ? options_.execute_horizon : static_cast<int>(policy_->horizon());
}

void PolicyController::reset(TaskEnv& env, uint64_t seed) {
  check_policy_fits(*policy_, env);
  episode_seed_ = seed;
  replans_ = 0;
  queue_.clear();
  next_ = 0;
}

Eigen::VectorXd PolicyController::act(TaskEnv& env) {
  if (next_ >= queue_.size()) {
    const TaskObservation obs = env.observe();
    const Observation o = policy_observation(*policy_, obs, env.task());
    ActOptions ao;
    ao.steps = options_.flow_steps;
    // A distinct, reproducible noise stream per chunk (splitmix-style mixing of the three seeds).
    uint64_t z = options_.seed * 0x9E3779B97F4A7C15ULL ^ (episode_seed_ + 0x632BE59BD9B4E019ULL) ^
                 (static_cast<uint64_t>(replans_) * 0xBF58476D1CE4E5B9ULL);
    z = (z ^ (z >> 31)) * 0x94D049BB133111EBULL;
    ao.seed = z ^ (z >> 29);
    const ActionChunk chunk = policy_->act(o, {env.robot_state()}, ao);
    const auto& cmds = chunk.commands.at(0);
    queue_.assign(cmds.begin(), cmds.begin() + std::min<size_t>(cmds.size(), static_cast<size_t>(execute_horizon())));
    next_ = 0;
    ++replans_;
  }
  // The chunk's absolute target for this step, as the action the environment decodes from where
  // the robot is now.
  return env.effector().encode_action(queue_[next_++], env.robot_state());
}

}  // namespace vtla::bench
