// A learned policy driving a task environment (vtla/tasks/policy_controller.hpp): observation
// mapping by key name, the effector compatibility check, chunk prediction, and execution of the
// first k decoded commands, each with its action re-encoded against the measured state.
#include "vtla/tasks/policy_controller.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "policy/chunk_seed.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/core/error.hpp"
#include "vtla/policy/policy.hpp"

namespace vtla::tasks {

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

// A config value in one line: scalars as written, lists in flow style.
std::string value_text(const ConfigNode& v) {
  if (v.is_scalar()) return v.as_string();
  if (v.is_null()) return "null";
  if (v.is_sequence()) {
    std::string out = "[";
    for (size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + value_text(v[i]);
    return out + "]";
  }
  std::string out = "{";
  for (const auto& [k, e] : v.items()) out += (out.size() > 1 ? ", " : "") + k + ": " + value_text(e);
  return out + "}";
}

// Value equality with numbers compared as numbers (0.1 == 0.10), lists element by element.
bool same_value(const ConfigNode& a, const ConfigNode& b) {
  if (a.is_scalar() && b.is_scalar()) {
    if (a.as_string() == b.as_string()) return true;
    try {
      const double x = a.as_float(), y = b.as_float();
      return std::abs(x - y) <= 1e-12 * std::max({1.0, std::abs(x), std::abs(y)});
    } catch (const Error&) {
      return false;
    }
  }
  if (a.is_sequence() && b.is_sequence()) {
    if (a.size() != b.size()) return false;
    for (size_t i = 0; i < a.size(); ++i)
      if (!same_value(a[i], b[i])) return false;
    return true;
  }
  return a == b;
}

std::string names_text(const std::vector<std::string>& v) {
  std::string out;
  for (const auto& n : v) out += (out.empty() ? "" : ", ") + n;
  return "[" + out + "]";
}

// The policy executes its own decoded commands in the environment and the episode records actions
// in the task's action space, so both effectors must give one action one meaning.
void check_effectors_agree(const Policy& policy, TaskEnv& env) {
  const TaskConfig& task = env.task();
  const EndEffector& mine = *policy.composition().end_effector();
  const EndEffector& theirs = env.effector();
  const ConfigNode& block = policy.config().at("policy").at("end_effector");
  const std::string who = "task " + task.name;
  auto differ = [&](const std::string& key, const std::string& a, const std::string& where_a, const std::string& b,
                    const std::string& where_b) {
    throw Error(task.source, "end_effector." + key + ": the policy's is " + a + (where_a.empty() ? "" : " (" + where_a + ")") +
                                 " but " + who + "'s is " + b + (where_b.empty() ? "" : " (" + where_b + ")") +
                                 "; the policy's commands would mean something else to this task (set the policy's "
                                 "end_effector." + key + " to the task's)");
  };
  const ConfigNode& my_type = block.at("type");
  const ConfigNode& their_type = task.effector.at("type");
  if (my_type.as_string() != their_type.as_string())
    differ("type", my_type.as_string(), my_type.loc().str(), their_type.as_string(), their_type.loc().str());
  const ConfigNode a = mine.decoding_config(), b = theirs.decoding_config();
  for (const auto& [key, v] : a.items()) {
    const ConfigNode* w = b.find(key);
    if (!w) differ(key, value_text(v), v.loc().str(), "not set", "");
    else if (!same_value(v, *w)) differ(key, value_text(v), v.loc().str(), value_text(*w), w->loc().str());
  }
  for (const auto& [key, w] : b.items())
    if (!a.find(key)) differ(key, "not set", "", value_text(w), w.loc().str());
  // The URDFs may be different files (a checkpoint's assets/ copy): compare the kinematics.
  const auto my_arm = mine.arm_chain().joint_names(), their_arm = theirs.arm_chain().joint_names();
  if (my_arm != their_arm) differ("arm chain joints", names_text(my_arm), "", names_text(their_arm), "");
  const auto my_eff = mine.effector_joint_names(), their_eff = theirs.effector_joint_names();
  if (my_eff != their_eff) differ("effector joints", names_text(my_eff), "", names_text(their_eff), "");
  const RobotState rs = env.robot_state();
  const Eigen::Isometry3d p = mine.tool_pose(rs), q = theirs.tool_pose(rs);
  const double dp = (p.translation() - q.translation()).norm();
  const double dr = Eigen::AngleAxisd(p.linear().transpose() * q.linear()).angle();
  if (dp > 1e-6 || dr > 1e-6)
    throw Error(task.source, "end_effector: the policy's TCP and " + who + "'s are " + std::to_string(dp * 1000) + " mm / " +
                                 std::to_string(dr) + " rad apart at the current joint angles (another URDF or tip_link: " +
                                 mine.summary() + " vs " + theirs.summary() + ")");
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
  check_effectors_agree(policy, env);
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
  observations_ = 0;
  queue_.clear();
  next_ = 0;
  history_.clear();
}

ControlStep PolicyController::act(TaskEnv& env) {
  const size_t T = static_cast<size_t>(policy_->history());
  const size_t left = queue_.size() - next_;  // commands left in the chunk, this step's included
  if (T > 1 && left > 0 && left < T) {
    // One of the T-1 steps before the next replan: its observation joins that replan's history.
    history_.push_back(policy_observation(*policy_, env.observe(), env.task()));
    ++observations_;
    if (history_.size() > T) history_.erase(history_.begin());
  }
  if (next_ >= queue_.size()) {
    const TaskObservation obs = env.observe();
    ++observations_;
    Observation o = policy_observation(*policy_, obs, env.task());
    if (T > 1) {
      history_.push_back(o);
      while (history_.size() < T) history_.insert(history_.begin(), history_.front());  // the episode's start
      while (history_.size() > T) history_.erase(history_.begin());
      o = stack_history(history_);
    }
    ActOptions ao;
    ao.steps = options_.flow_steps;
    ao.seed = detail::chunk_noise_seed(options_.seed, episode_seed_, replans_);
    // Decoded (and IK-solved) from the state measured now: the chunk's commands are executed from here.
    const ActionChunk chunk = policy_->act(o, {env.robot_state()}, ao);
    const auto& cmds = chunk.commands.at(0);
    queue_.assign(cmds.begin(), cmds.begin() + std::min<size_t>(cmds.size(), static_cast<size_t>(execute_horizon())));
    next_ = 0;
    ++replans_;
  }
  const EffectorCommand& cmd = queue_[next_++];
  ControlStep step;
  // What the task's effector would decode into this command from where the robot is now.
  step.action = env.effector().encode_action(cmd, env.robot_state());
  if (cmd.arm_q.size() == env.effector().arm_chain().dof()) step.command = cmd;
  return step;
}

}  // namespace vtla::tasks
