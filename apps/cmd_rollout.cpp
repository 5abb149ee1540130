// vtla rollout: runs a policy on a benchmark task for N seeded episodes over a worker pool and
// writes metrics.csv and summary.md (docs/tasks.md, "Metrics"), both atomically; optionally an MP4
// per episode (both cameras, tactile inset), a trajectory plot and a tactile strip. A failed,
// diverged or erroring episode is a recorded failure with its reason, never an abort. Policies:
// `expert` (the scripted expert) or a variant config / checkpoint directory (a learned policy
// executing action chunks, replanning every --execute-horizon steps). With --control-loop a learned
// policy runs through vtla::ControlLoop instead, as a deployment would: episodes paced in wall-clock
// real time at the task's rate, the next chunk predicted on a worker thread (async or sync), stale
// steps dropped, the last command held when a chunk is late; the timing statistics go to
// OUT/control_loop.md.
#include <cstdio>
#include <filesystem>
#include <cstdlib>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "vtla/tasks/task.hpp"
#include "vtla/tasks/loop_controller.hpp"
#include "vtla/tasks/media.hpp"
#include "vtla/tasks/policy_controller.hpp"
#include "vtla/tasks/pool.hpp"
#include "vtla/policy/composition.hpp"
#include "vtla/core/error.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/sim/sim.hpp"

namespace fs = std::filesystem;

namespace vtla::cli {

namespace {

struct RolloutArgs {
  std::string task = "pick_place_gripper", policy, out, touch = "on", objects;
  int episodes = 10;
  uint64_t seed = 0;
  bool quiet = false;
  // Pool and LibTorch.
  int workers = 0, threads = 0;
  // Learned policies.
  std::string weights, scale;
  std::vector<std::string> sets;
  bool random_init = false;
  int execute_horizon = 0, flow_steps = 0;
  // Task overrides.
  int max_steps = 0, image_size = 0;
  // Pictures.
  std::string video;
  bool plot = false, strip = false;
  int media_episodes = 3;
  // The real-time control loop (learned policies).
  bool control_loop = false, ensemble = false;
  std::string loop_mode = "async";
  double threshold = 0.5, ensemble_m = 0.01, inference_delay_ms = 0;
};

// The square camera size the policy reads (0 when it reads no camera).
int policy_image_size(const Policy& p) {
  for (const auto& k : p.observation_keys())
    if (k.key.rfind("images/", 0) == 0 && k.shape.size() == 3) return static_cast<int>(k.shape[0]);
  return 0;
}

std::string media_name(const tasks::EpisodePlan& p, const std::string& ext) {
  char b[32];
  std::snprintf(b, sizeof b, "episode_%04d_", p.index);
  return b + p.object + ext;
}

void rollout(const RolloutArgs& a) {
  // llvmpipe's raster threads cost more than they give on 64-96 px frames (bench_tasks: 250 -> 305
  // steps/s per core with both cameras, and they defeat the worker pool): one per context unless
  // the caller chose. Read when EGL first initialises Mesa, so set before any environment exists.
  setenv("LP_NUM_THREADS", "1", /*overwrite=*/0);
  const bool expert = a.policy == "expert";
  if (!expert && a.touch != "on") throw Error("vtla rollout --expert-touch", "applies to --policy expert only");
  if (expert && a.control_loop) throw Error("vtla rollout --control-loop", "applies to a learned policy, not --policy expert");
  const bool loop_opts = a.loop_mode != "async" || a.threshold != 0.5 || a.ensemble || a.ensemble_m != 0.01 || a.inference_delay_ms != 0;
  if (!a.control_loop && loop_opts)
    throw Error("vtla rollout", "--loop-mode, --threshold, --temporal-ensemble, --ensemble-m and --inference-delay-ms apply to --control-loop");
  tasks::TaskConfig task = tasks::TaskConfig::load(tasks::find_task(a.task));
  if (a.max_steps > 0) task.max_steps = a.max_steps;
  std::vector<std::string> objects;
  if (a.objects.empty()) {
    objects = task.object_names(false);
    for (const auto& o : task.object_names(true)) objects.push_back(o);
  } else {
    for (const auto& o : split_list(a.objects)) objects.push_back(task.object(o).name);
  }
  const int hw = std::max(1u, std::thread::hardware_concurrency());
  // The scripted expert is cheap to copy per worker; a learned policy is loaded once per worker and
  // runs LibTorch's own threads, so it defaults to one worker.
  const int workers = std::max(1, std::min(a.workers > 0 ? a.workers : (expert ? hw : 1), a.episodes));
  // With the control loop each worker's control thread (simulation, rendering) runs beside its
  // inference thread: leave it a core.
  const int threads = a.threads > 0 ? a.threads : std::max(1, hw / workers - (a.control_loop ? 1 : 0));

  std::vector<std::shared_ptr<Policy>> policies;
  int image = a.image_size;
  if (!expert) {
    const PolicyArgs source{"vtla rollout --policy", a.policy, a.weights, a.scale, a.sets, a.seed, 0, a.random_init};
    for (int w = 0; w < workers; ++w) policies.push_back(std::make_shared<Policy>(open_policy(source)));
    if (!image) image = policy_image_size(*policies[0]);  // render what the policy reads
    apply_runtime({"cpu", "float32", threads, 0});
  }
  if (image > 0) task.image_width = task.image_height = image;
  const bool render = !a.video.empty() || (!expert && policy_image_size(*policies[0]) > 0);
  const auto effector = tasks::make_effector(task, default_registry());
  const tasks::PolicyControllerOptions pco{a.execute_horizon, a.flow_steps, a.seed};
  const auto plan = tasks::plan_episodes(task, objects, a.episodes, a.seed);

  tasks::LoopControllerOptions lco;
  lco.loop.execute_horizon = a.execute_horizon;
  lco.loop.mode = a.loop_mode == "sync" ? InferenceMode::Sync : InferenceMode::Async;
  lco.loop.threshold = a.threshold;
  lco.loop.ensemble = a.ensemble;
  lco.loop.ensemble_m = a.ensemble_m;
  lco.loop.inference_delay_ms = a.inference_delay_ms;
  lco.flow_steps = a.flow_steps;
  lco.seed = a.seed;
  std::mutex timing_mu;
  ControlStats timing;  // every episode's, merged
  lco.on_episode = [&](const ControlStats& s) {
    std::lock_guard<std::mutex> g(timing_mu);
    timing.merge(s);
  };

  auto make_env = [&](int) { return tasks::make_env(task, effector, render); };
  if (render || !expert) {
    // Fail once, clearly, before any episode: no EGL for the cameras (the renderer is made at the
    // first reset), or a policy that cannot drive this task.
    const auto env = make_env(0);
    try {
      env->reset(plan[0].object, plan[0].seed, plan[0].cell);
    } catch (const sim::EglError& e) {
      throw Error("vtla rollout", std::string(a.video.empty() ? "the policy reads camera images" : "--video") +
                                      ", which needs headless EGL rendering: " + e.what());
    }
    if (!expert) tasks::check_policy_fits(*policies[0], *env);
  }
  fs::create_directories(a.out);
  const bool video_file = !a.video.empty() && fs::path(a.video).extension() == ".mp4";
  if (!a.video.empty() && !video_file) fs::create_directories(a.video);
  if (a.plot) fs::create_directories(fs::path(a.out) / "plots");
  if (a.strip) fs::create_directories(fs::path(a.out) / "tactile");

  tasks::PoolSpec spec;
  spec.workers = workers;
  spec.make_env = make_env;
  spec.make_controller = [&](int w) -> std::unique_ptr<tasks::Controller> {
    if (expert) return tasks::make_expert({a.touch == "on", 0, 3});
    if (a.control_loop) return std::make_unique<tasks::LoopController>(policies[static_cast<size_t>(w)], lco);
    return std::make_unique<tasks::PolicyController>(policies[static_cast<size_t>(w)], pco);
  };
  const int media_n = video_file ? 1 : (a.media_episodes > 0 ? a.media_episodes : a.episodes);
  if (!a.video.empty() || a.plot || a.strip)
    spec.make_recorder = [&](const tasks::EpisodePlan& p) -> std::unique_ptr<tasks::EpisodeRecorder> {
      if (p.index >= media_n) return nullptr;
      tasks::MediaOptions m;
      if (!a.video.empty()) m.video = video_file ? a.video : (fs::path(a.video) / media_name(p, ".mp4")).string();
      if (a.plot) m.plot = (fs::path(a.out) / "plots" / media_name(p, ".png")).string();
      if (a.strip) m.tactile_strip = (fs::path(a.out) / "tactile" / media_name(p, ".png")).string();
      m.title = task.name + " episode " + std::to_string(p.index) + " (" + p.object + ")";
      return tasks::make_episode_media(task, m);
    };

  std::string policy_text = expert ? "expert (touch " + a.touch + ")" : fs::path(a.policy).filename().string();
  if (!expert) {
    const int k = a.execute_horizon > 0 ? a.execute_horizon : static_cast<int>(policies[0]->horizon());
    policy_text += ", executing " + std::to_string(k) + " of " + std::to_string(policies[0]->horizon()) +
                   " actions per chunk, LibTorch threads " + std::to_string(threads);
    if (a.control_loop) {
      char b[160];
      std::snprintf(b, sizeof b, ", control loop at %g Hz (%s", task.control_hz, a.loop_mode.c_str());
      policy_text += b;
      if (a.loop_mode == "async") std::snprintf(b, sizeof b, ", threshold %g", a.threshold), policy_text += b;
      if (a.ensemble) std::snprintf(b, sizeof b, ", temporal ensemble m %g", a.ensemble_m), policy_text += b;
      if (a.inference_delay_ms > 0) std::snprintf(b, sizeof b, ", +%g ms per inference", a.inference_delay_ms), policy_text += b;
      policy_text += ")";
    }
  }
  if (!a.quiet)
    std::cerr << "rollout: " << task.name << ", policy " << policy_text << ", " << a.episodes << " episodes on " << workers
              << " worker" << (workers > 1 ? "s" : "") << "\n";

  std::vector<eval::EpisodeMetrics> rows;
  ProgressBar bar("episodes");
  tasks::run_pool(plan, spec, [&](tasks::EpisodeResult& r) {
    rows.push_back(r.metrics);
    if (!a.quiet) bar.update(rows.size(), static_cast<size_t>(a.episodes), r.plan.object + (r.metrics.success ? " ok" : " fail"));
    return true;
  });
  eval::write_text_atomic((fs::path(a.out) / "metrics.csv").string(), eval::metrics_csv(rows));
  const std::string title = task.name + ": policy " + policy_text + ", " + std::to_string(a.episodes) + " episodes, seed " +
                            std::to_string(a.seed);
  const std::string summary = eval::summary_markdown(rows, title);
  eval::write_text_atomic((fs::path(a.out) / "summary.md").string(), summary);
  std::cout << summary;
  if (a.control_loop) {
    // Every episode's statistics arrived when its controller was destroyed (the pool is done).
    const std::string t = "# " + title + "\n\n" + timing.summary();
    eval::write_text_atomic((fs::path(a.out) / "control_loop.md").string(), t);
    std::cout << "\n" << timing.summary();
  }
}

}  // namespace

void add_rollout_command(CLI::App& app) {
  auto a = std::make_shared<RolloutArgs>();
  auto* c = app.add_subcommand("rollout", "Run a policy on a benchmark task; write metrics.csv and summary.md");
  c->add_option("--task", a->task, "Task name (configs/tasks/<name>.yaml) or file")->capture_default_str();
  c->add_option("--policy", a->policy, "expert, a variant config or a checkpoint directory")->required();
  c->add_option("--episodes", a->episodes, "Episodes (objects cycle, then grid cells)")->check(CLI::Range(1, 1000000))->capture_default_str();
  c->add_option("--out", a->out, "Output directory")->required();
  c->add_option("--seed", a->seed, "Seed of the episode plan (and of a learned policy's noise / random init)");
  c->add_option("--expert-touch", a->touch, "The expert's tactile/contact checks")->check(CLI::IsMember({"on", "off"}))->capture_default_str();
  c->add_option("--objects", a->objects, "Comma-separated object ids (default: all, training then unseen)");
  c->add_option("--workers", a->workers,
                "Worker threads, each with its own environment (default: the hardware threads for the expert, 1 for a learned policy)")
      ->check(CLI::Range(1, 256));
  c->add_option("--threads", a->threads, "LibTorch (and OpenBLAS) intra-op threads (default: hardware threads / workers)")
      ->check(CLI::Range(1, 256));
  c->add_option("--execute-horizon", a->execute_horizon,
                "Actions executed from each predicted chunk before replanning (default 0: the whole chunk)")
      ->check(CLI::Range(0, 100000));
  c->add_option("--flow-steps", a->flow_steps, "Flow/diffusion steps per chunk (default: the head's)")->check(CLI::Range(0, 10000));
  c->add_option("--weights", a->weights, "Checkpoint directory whose weights (and norm stats) to load");
  c->add_option("--scale", a->scale, "tiny | paper (swaps the variant's scale file)");
  c->add_option("--set", a->sets, "Override a.b.c=value in the variant config, repeatable");
  c->add_flag("--random-init", a->random_init, "Compose the variant with fresh weights (seeded by --seed)");
  c->add_option("--max-steps", a->max_steps, "Override the task's max_steps (short test episodes)")->check(CLI::Range(1, 1000000));
  c->add_option("--image-size", a->image_size, "Camera size in pixels (default: the policy's, else the task's)")->check(CLI::Range(8, 4096));
  c->add_option("--video", a->video, "Directory for one MP4 per episode, or FILE.mp4 for the first episode (needs EGL)");
  c->add_flag("--plot", a->plot, "Trajectory plots (TCP X/Y/Z, gripper) in OUT/plots/");
  c->add_flag("--tactile-strip", a->strip, "Tactile-image strips over each episode in OUT/tactile/");
  c->add_option("--media-episodes", a->media_episodes, "Episodes that get videos/plots/strips, from the first (0 = all)")
      ->check(CLI::Range(0, 1000000))
      ->capture_default_str();
  c->add_flag("--control-loop", a->control_loop,
              "Run a learned policy through the real-time control loop: episodes paced at the task's rate, inference on a "
              "worker thread; timing statistics in OUT/control_loop.md");
  c->add_option("--loop-mode", a->loop_mode, "Control loop: async (next chunk requested at the threshold) or sync (when the queue is empty)")
      ->check(CLI::IsMember({"async", "sync"}))
      ->capture_default_str();
  c->add_option("--threshold", a->threshold,
                "Control loop, async: request the next chunk when the actions left are <= this fraction of the executed horizon")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c->add_flag("--temporal-ensemble", a->ensemble, "Control loop: blend overlapping chunks (ACT's temporal ensembling)");
  c->add_option("--ensemble-m", a->ensemble_m, "Temporal ensembling weights exp(-m i), i = 0 the oldest prediction")
      ->check(CLI::Range(0.0, 1e6))
      ->capture_default_str();
  c->add_option("--inference-delay-ms", a->inference_delay_ms, "Control loop: add this delay to every inference (a slowed policy)")
      ->check(CLI::Range(0.0, 1e6));
  c->add_flag("--quiet", a->quiet, "No progress bar");
  c->callback([a] { rollout(*a); });
}

}  // namespace vtla::cli
