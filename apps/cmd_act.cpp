// vtla act CONFIG --obs FILE --out FILE: one observation in, one action chunk out.
//   vtla act configs/variants/omnivtla.yaml --random-init --example-obs obs.safetensors
//   vtla act configs/variants/omnivtla.yaml --random-init --obs obs.safetensors --prompt "..." --out chunk.safetensors
//   vtla act configs/variants/vla_pi0.yaml --scale paper --random-init --profile --repeat 3
//     (no --obs: an example observation; times each stage, median of 3 after a warm-up)
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include <torch/torch.h>

#include "commands.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/policy/threading.hpp"

namespace fs = std::filesystem;

namespace vtla::cli {

namespace {

// The obs file: tensors named by observation key, plus optional robot/arm_q, robot/effector_q.
Observation read_observation(const std::string& path, const Policy& policy, const std::string& prompt,
                             std::vector<RobotState>& robot) {
  TensorMap t = load_tensors(path);
  Observation obs;
  for (auto& [k, v] : t) {
    if (k.rfind("images/", 0) == 0) obs.images[k] = v;
    else if (k.rfind("tactile/", 0) == 0) obs.tactile[k] = v;
    else if (k == "state") obs.state = v;
  }
  for (const auto& key : policy.observation_keys())
    if (!t.count(key.key)) {
      std::string have;
      for (const auto& [k, v] : t) have += (have.empty() ? "" : ", ") + k;
      std::vector<int64_t> per_sample = key.shape;  // with a history of T steps: [T, ...] per sample
      if (policy.history() > 1) per_sample.insert(per_sample.begin(), policy.history());
      throw Error(path, "missing observation '" + key.key + "' " + shape_string(per_sample) + " " + key.dtype +
                            " (the file has: " + (have.empty() ? "nothing" : have) + "; `vtla act CONFIG --example-obs FILE` writes a valid one)");
    }
  const int64_t B = obs.batch_size();
  obs.prompt.assign(static_cast<size_t>(B), prompt);
  if (t.count("robot/arm_q")) {
    torch::Tensor q = t.at("robot/arm_q").to(torch::kFloat64).contiguous();
    torch::Tensor e = t.count("robot/effector_q") ? t.at("robot/effector_q").to(torch::kFloat64).contiguous() : torch::Tensor();
    if (q.dim() != 2 || q.size(0) != B) throw Error(path, "robot/arm_q must be [B,dof], got " + shape_string(shape_of(q)));
    for (int64_t b = 0; b < B; ++b) {
      RobotState rs;
      rs.arm_q = Eigen::Map<const Eigen::VectorXd>(q[b].data_ptr<double>(), q.size(1));
      if (e.defined()) rs.effector_q = Eigen::Map<const Eigen::VectorXd>(e[b].data_ptr<double>(), e.size(1));
      robot.push_back(rs);
    }
  }
  return obs;
}

void write_example(const std::string& path, const Policy& policy, uint64_t seed) {
  std::vector<RobotState> robot;
  Observation obs = policy.example_observation(1, seed, &robot);
  TensorMap out;
  for (auto& [k, v] : obs.images) out[k] = v;
  for (auto& [k, v] : obs.tactile) out[k] = v;
  if (obs.state.defined()) out["state"] = obs.state;
  out["robot/arm_q"] = torch::from_blob(robot[0].arm_q.data(), {1, robot[0].arm_q.size()}, torch::kFloat64).clone();
  if (robot[0].effector_q.size())
    out["robot/effector_q"] = torch::from_blob(robot[0].effector_q.data(), {1, robot[0].effector_q.size()}, torch::kFloat64).clone();
  save_tensors(path, out, {{"format", "vtla-observation"}, {"prompt", obs.prompt[0]}});
  std::cout << "wrote " << path << ":\n";
  const int64_t T = policy.history();
  const std::string lead = T > 1 ? " (batch first, then " + std::to_string(T) + " observation steps, oldest first)" : " (batch first)";
  for (const auto& k : policy.observation_keys())
    std::cout << "  " << k.key << "  " << k.dtype << " " << shape_string(k.shape) << lead << "  " << k.doc << "\n";
  std::cout << "  robot/arm_q, robot/effector_q  float64 [B,n]  the robot state the chunk's relative actions start from\n";
}

void write_chunk(const std::string& path, const ActionChunk& chunk, const Policy& policy) {
  const int64_t B = chunk.batch(), H = chunk.horizon();
  torch::Tensor pose = torch::zeros({B, H, 4, 4}, torch::kFloat64), target = torch::zeros({B, H, 4, 4}, torch::kFloat64);
  torch::Tensor ik_ok = torch::zeros({B, H}, torch::kBool), ik_err = torch::zeros({B, H, 2}, torch::kFloat64);
  torch::Tensor width = torch::zeros({B, H}, torch::kFloat64);
  torch::Tensor clamped = torch::zeros({B, H}, torch::kBool);
  int64_t nq = chunk.commands[0][0].effector_q.size(), na = chunk.commands[0][0].arm_q.size();
  torch::Tensor eq = torch::zeros({B, H, nq}, torch::kFloat64), aq = torch::zeros({B, H, na}, torch::kFloat64);
  for (int64_t b = 0; b < B; ++b)
    for (int64_t h = 0; h < H; ++h) {
      const EffectorCommand& c = chunk.commands[b][h];
      for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k) {
          pose[b][h][r][k] = c.tool_pose.matrix()(r, k);
          target[b][h][r][k] = c.target_pose.matrix()(r, k);
        }
      ik_ok[b][h] = c.ik_converged;
      ik_err[b][h][0] = c.ik_position_error;
      ik_err[b][h][1] = c.ik_rotation_error;
      width[b][h] = c.gripper_width;
      clamped[b][h] = c.clamped;
      for (int64_t j = 0; j < nq; ++j) eq[b][h][j] = c.effector_q[j];
      for (int64_t j = 0; j < na && j < c.arm_q.size(); ++j) aq[b][h][j] = c.arm_q[j];
    }
  // actions_raw: the chunk in the robot's units (norm stats undone), float32 as `vtla serve` replies it.
  TensorMap out{{"actions", chunk.actions.contiguous()},
                {"actions_raw", policy.raw_actions(chunk.actions).to(torch::kFloat32).contiguous()},
                {"commands/tool_pose", pose},
                {"commands/gripper_width", width}, {"commands/clamped", clamped}};
  if (nq) out["commands/effector_q"] = eq;
  // With IK: tool_pose is where arm_q puts the tool, target_pose what the action asked for (they
  // differ where IK failed: ik_converged false, ik_error [m, rad] says by how much).
  out["commands/target_pose"] = target;
  if (na) {
    out["commands/arm_q"] = aq;
    out["commands/ik_converged"] = ik_ok;
    out["commands/ik_error"] = ik_err;
  }
  save_tensors(path, out, {{"format", "vtla-action-chunk"}});
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0.0 : n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double peak_rss_gb() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_maxrss) / (1024.0 * 1024.0);  // ru_maxrss is in KiB on Linux
}

// --profile: one warm-up act(), then `repeat` timed ones; prints each stage's median wall time
// and one machine-readable line (bench/paper_scale.sh reads it).
void profile_act(Policy& policy, const Observation& obs, const std::vector<RobotState>& robot, ActOptions options,
                 int repeat, double compose_s) {
  std::vector<std::string> order;
  std::map<std::string, std::vector<double>> stages;
  std::vector<double> totals;
  for (int r = 0; r <= repeat; ++r) {
    std::vector<StageTime> times;
    options.timings = &times;
    const auto t0 = std::chrono::steady_clock::now();
    policy.act(obs, robot, options);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    std::fprintf(stderr, "\ract %d/%d (%s): %.1f ms", r, repeat, r == 0 ? "warm-up" : "timed", ms);
    if (r == 0) continue;
    totals.push_back(ms);
    for (const StageTime& t : times) {
      if (!stages.count(t.stage)) order.push_back(t.stage);
      stages[t.stage].push_back(t.ms);
    }
  }
  std::fprintf(stderr, "\n");
  const double total = median(totals);
  std::printf("%s, %s\n", policy.composition().name().c_str(), threading_info().summary().c_str());
  std::printf("| stage | median ms | share |\n|---|---|---|\n");
  for (const std::string& s : order)
    std::printf("| %s | %.2f | %.1f%% |\n", s.c_str(), median(stages[s]), 100.0 * median(stages[s]) / total);
  std::printf("| act() | %.2f | |\n", total);
  std::printf("act_ms=%.3f compose_s=%.2f repeats=%d threads=%d rss_gb=%.2f\n", total, compose_s, repeat,
              threading_info().intra_op, peak_rss_gb());
}

}  // namespace

void add_act_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("act", "Run a policy on one observation and write the action chunk");
  struct Args {
    std::string config, weights, obs, out, example, scale, prompt;
    std::vector<std::string> sets;
    uint64_t seed = 0;
    int steps = 0, threads = 0, repeat = 3;
    bool random_init = false, no_cache = false, profile = false;
  };
  auto a = std::make_shared<Args>();
  cmd->add_option("config", a->config, "Variant config (or a checkpoint directory written by Policy::save)")->required();
  cmd->add_option("--weights", a->weights, "Checkpoint directory whose weights.safetensors (and norm stats) to load");
  cmd->add_option("--obs", a->obs, "Observation safetensors: tensors named by key (images/base, tactile/gripper, state)");
  cmd->add_option("--prompt", a->prompt, "Language instruction (default: the config's observation.prompt)");
  cmd->add_option("--out", a->out, "Output safetensors: actions [1,H,A] (normalised), actions_raw (robot units) and commands/*");
  cmd->add_option("--example-obs", a->example, "Write a valid example observation for this config and exit");
  cmd->add_option("--seed", a->seed, "Seeds the noise and, with --random-init, the weights");
  cmd->add_option("--steps", a->steps, "Flow/diffusion steps (default: the head's)");
  cmd->add_option("--scale", a->scale, "tiny | paper (swaps the variant's scale file)");
  cmd->add_option("--set", a->sets, "Override a.b.c=value, repeatable");
  cmd->add_flag("--random-init", a->random_init, "Compose with fresh weights instead of the init: sources");
  cmd->add_flag("--no-cache", a->no_cache, "Recompute the prefix at every flow step (for comparison)");
  cmd->add_option("--threads", a->threads, "LibTorch intra-op and OpenBLAS threads (default: the config's runtime.threads)")
      ->check(CLI::Range(1, 256));
  cmd->add_flag("--profile", a->profile,
                "Time each stage (prepare, encoders, fusion, head, decode): median of --repeat after a warm-up; "
                "without --obs on an example observation");
  cmd->add_option("--repeat", a->repeat, "Timed act() calls for --profile (default 3)")->check(CLI::Range(1, 1000));
  cmd->callback([a] {
    const auto t0 = std::chrono::steady_clock::now();
    Policy policy = open_policy({"vtla act", a->config, a->weights, a->scale, a->sets, a->seed, a->threads, a->random_init});
    if (a->threads > 0) set_threads(a->threads);  // a checkpoint directory carries its own runtime.threads
    const double compose_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (!a->example.empty()) {
      write_example(a->example, policy, a->seed);
      return;
    }
    if (!a->profile && (a->obs.empty() || a->out.empty()))
      throw Error("act", "--obs FILE and --out FILE are required (or --example-obs FILE, or --profile)");
    std::vector<RobotState> robot;
    std::string prompt = a->prompt;
    if (prompt.empty()) prompt = policy.config().at("policy").at("observation").at("prompt").as_string();
    Observation obs = a->obs.empty() ? policy.example_observation(1, a->seed, &robot)
                                     : read_observation(a->obs, policy, prompt, robot);
    if (a->obs.empty() && !a->prompt.empty()) obs.prompt.assign(1, a->prompt);
    policy.train(false);
    ActOptions options;
    options.seed = a->seed;
    options.steps = a->steps;
    options.use_cache = !a->no_cache;
    if (a->profile) {
      profile_act(policy, obs, robot, options, a->repeat, compose_s);
      if (a->out.empty()) return;
    }
    ActionChunk chunk = policy.act(obs, robot, options);
    write_chunk(a->out, chunk, policy);
    std::cout << "wrote " << a->out << ": actions " << shape_string(shape_of(chunk.actions)) << ", "
              << chunk.horizon() << " commands per batch element\n";
  });
}

}  // namespace vtla::cli
