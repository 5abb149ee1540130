// A policy driving the simulated pick_place_gripper task in real time through vtla::ControlLoop,
// as it would drive a robot: the task steps once per control tick at its rate (30 Hz), paced by the
// loop on the wall clock, while the next action chunk is predicted on a worker thread. Episodes
// follow one another until --seconds of control have run; then the loop's timing statistics
// (jitter, inference latency, late chunks, held ticks) are printed.
//
//   control_loop --policy CONFIG|CKPT_DIR [--random-init] [--seconds 60] [--mode async|sync]
//                [--threshold 0.5] [--execute-horizon K] [--ensemble M] [--inference-delay-ms D]
//                [--flow-steps S] [--threads T] [--task pick_place_gripper] [--seed S]
//
// CONFIG is a variant file or a name under the installed configs' variants/ (vla_pi0).
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "vtla/core/config_dirs.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/policy/threading.hpp"
#include "vtla/serve/control_loop.hpp"
#include "vtla/tasks/policy_controller.hpp"
#include "vtla/tasks/task.hpp"
#include "vtla/tasks/task_robot.hpp"

namespace fs = std::filesystem;

namespace {

struct Args {
  std::string policy, task = "pick_place_gripper", mode = "async";
  bool random_init = false;
  double seconds = 60, threshold = 0.5, ensemble_m = -1, delay_ms = 0;
  int execute_horizon = 0, flow_steps = 0, threads = 1;
  unsigned long long seed = 0;
};

int usage() {
  std::cerr << "usage: control_loop --policy CONFIG|CKPT_DIR [--random-init] [--seconds 60] [--mode async|sync]\n"
               "                    [--threshold 0.5] [--execute-horizon K] [--ensemble M] [--inference-delay-ms D]\n"
               "                    [--flow-steps S] [--threads T] [--task pick_place_gripper] [--seed S]\n";
  return 2;
}

// A variant file, or variants/<name>.yaml in the config directories (the installed configs).
std::string find_variant(const std::string& name) {
  if (fs::exists(name)) return name;
  for (const std::string& dir : vtla::default_config_dirs()) {
    const fs::path p = fs::path(dir) / "variants" / (name + ".yaml");
    if (fs::is_regular_file(p)) return p.string();
  }
  throw vtla::Error("--policy " + name, "neither a file, a checkpoint directory nor a variant name under variants/");
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&]() -> std::string {
      if (i + 1 >= argc) throw vtla::Error(k, "needs a value");
      return argv[++i];
    };
    try {
      if (k == "--policy") a.policy = next();
      else if (k == "--task") a.task = next();
      else if (k == "--mode") a.mode = next();
      else if (k == "--random-init") a.random_init = true;
      else if (k == "--seconds") a.seconds = std::stod(next());
      else if (k == "--threshold") a.threshold = std::stod(next());
      else if (k == "--ensemble") a.ensemble_m = std::stod(next());
      else if (k == "--inference-delay-ms") a.delay_ms = std::stod(next());
      else if (k == "--execute-horizon") a.execute_horizon = std::stoi(next());
      else if (k == "--flow-steps") a.flow_steps = std::stoi(next());
      else if (k == "--threads") a.threads = std::stoi(next());
      else if (k == "--seed") a.seed = std::stoull(next());
      else return usage();
    } catch (const std::logic_error&) {
      return usage();
    } catch (const vtla::Error& e) {
      std::cerr << "control_loop: " << e.what() << "\n";
      return usage();
    }
  }
  if (a.policy.empty() || (a.mode != "async" && a.mode != "sync")) return usage();
  // One llvmpipe raster thread per context: faster on small frames, and it leaves the cores to
  // the control and inference threads (as `vtla rollout` sets it).
  setenv("LP_NUM_THREADS", "1", 0);
  try {
    vtla::PluginRegistry registry;
    registry.load_default();
    auto policy = std::make_shared<vtla::Policy>([&] {
      if (fs::is_directory(a.policy)) return vtla::Policy::load(a.policy, registry);
      vtla::PolicyOptions o;
      o.random_init = a.random_init;
      if (a.random_init) o.overrides.push_back("runtime.seed=" + std::to_string(a.seed));
      return vtla::Policy::from_config(find_variant(a.policy), registry, o);
    }());
    vtla::set_threads(a.threads);

    vtla::tasks::TaskConfig task = vtla::tasks::TaskConfig::load(vtla::tasks::find_task(a.task));
    bool cameras = false;
    for (const auto& key : policy->observation_keys())
      if (key.key.rfind("images/", 0) == 0 && key.shape.size() == 3) {
        task.image_width = task.image_height = static_cast<int>(key.shape[0]);  // render what the policy reads
        cameras = true;
      }
    const int64_t total = static_cast<int64_t>(a.seconds * task.control_hz + 0.5);
    task.max_steps = static_cast<int>(std::max<int64_t>(total, 1));  // one episode may fill the whole run
    auto env = vtla::tasks::make_env(task, vtla::tasks::make_effector(task, registry), cameras);

    vtla::ControlLoopOptions o;
    o.rate_hz = task.control_hz;
    o.mode = a.mode == "sync" ? vtla::InferenceMode::Sync : vtla::InferenceMode::Async;
    o.threshold = a.threshold;
    o.execute_horizon = a.execute_horizon;
    o.ensemble = a.ensemble_m >= 0;
    o.ensemble_m = a.ensemble_m >= 0 ? a.ensemble_m : 0.01;
    o.inference_delay_ms = a.delay_ms;
    o.history = static_cast<int>(policy->history());
    vtla::ControlLoop loop(vtla::policy_predictor(policy, {a.flow_steps, a.seed}), o);
    vtla::tasks::TaskRobot robot(*env, *policy);

    std::cout << "control_loop: " << task.name << " at " << task.control_hz << " Hz for " << a.seconds << " s, policy "
              << fs::path(a.policy).filename().string() << " (chunk " << policy->horizon() << "), " << a.mode
              << (a.mode == "async" ? " threshold " : "");
    if (a.mode == "async") std::cout << a.threshold;
    std::cout
              << (o.ensemble ? ", temporal ensemble" : "") << ", +" << a.delay_ms << " ms per inference, "
              << vtla::threading_info().summary() << "\n";
    const auto plan = vtla::tasks::plan_episodes(task, task.object_names(false), 100000, a.seed);
    vtla::ControlStats all;
    int successes = 0, episodes = 0;
    for (const auto& p : plan) {
      if (all.ticks >= total) break;
      env->reset(p.object, p.seed, p.cell);
      vtla::tasks::check_policy_fits(*policy, *env);
      const vtla::ControlStats s = loop.run(robot, total - all.ticks, p.seed);
      all.merge(s);
      ++episodes;
      successes += env->success() ? 1 : 0;
      std::cout << "episode " << p.index << " (" << p.object << "): " << s.ticks << " ticks, "
                << (env->success()            ? "success"
                    : !env->failure().empty() ? env->failure()
                    : env->done()             ? "timeout"
                                              : "still running at the time limit")
                << "\n";
    }
    std::cout << "\n" << all.summary();
    const vtla::Percentiles j = all.jitter(), inf = all.inference();
    std::printf("\n%d episode(s), %d success(es); jitter p99 %.3f ms, inference p50 %.1f ms p99 %.1f ms, late chunks %lld, held ticks %lld\n",
                episodes, successes, j.p99, inf.p50, inf.p99, static_cast<long long>(all.late_chunks),
                static_cast<long long>(all.held_ticks));
  } catch (const vtla::Error& e) {
    std::cerr << "control_loop: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
