// vtla datagen demos: scripted-expert demonstrations of a benchmark task, recorded in the episode
// format (docs/data.md) through the atomic EpisodeWriter, over a worker pool: episodes are appended
// in plan order, so the file does not depend on the number of workers.
#include <cstdlib>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "vtla/tasks/action_noise.hpp"
#include "vtla/tasks/task.hpp"
#include "vtla/tasks/pool.hpp"
#include "vtla/core/error.hpp"

namespace vtla::cli {

namespace {

struct DemoArgs {
  std::string task = "pick_place_gripper", out, objects;
  int n = 0, workers = 0;
  uint64_t seed = 0;
  tasks::ActionNoise noise;
  bool no_render = false, quiet = false;
};

void demos(const DemoArgs& a) {
  // llvmpipe's raster threads cost more than they give on 64-96 px frames (bench_tasks: 250 -> 305
  // steps/s per core with both cameras, and they defeat the worker pool): one per context unless
  // the caller chose. Read when EGL first initialises Mesa, so set before any environment exists.
  setenv("LP_NUM_THREADS", "1", /*overwrite=*/0);
  const tasks::TaskConfig task = tasks::TaskConfig::load(tasks::find_task(a.task));
  const std::vector<std::string> objects =
      a.objects.empty() ? task.object_names(false) : std::vector<std::string>();
  std::vector<std::string> chosen = objects;
  if (!a.objects.empty()) {
    size_t s = 0;
    while (s <= a.objects.size()) {
      size_t e = a.objects.find(',', s);
      if (e == std::string::npos) e = a.objects.size();
      chosen.push_back(task.object(a.objects.substr(s, e - s)).name);
      s = e + 1;
    }
  }
  if (chosen.empty())  // e.g. pick_place_soft: every object is held out of demonstrations
    throw Error(task.source, "task " + task.name + " has no training objects (all are unseen); name some with --objects");
  // The paper's counts: 40 per object, 54 per peg (the task file's demos_per_object).
  const int n = a.n > 0 ? a.n : task.demos_per_object * static_cast<int>(chosen.size());
  const auto effector = tasks::make_effector(task, default_registry());
  std::string source = "mujoco 2.2 " + task.name + " (scripted expert";
  if (a.noise.position_std > 0)
    source += ", action noise " + (std::ostringstream() << a.noise.position_std).str() + " m over " +
              (std::ostringstream() << a.noise.correlation_steps).str() + " steps";
  EpisodeWriter writer(a.out, {source + ")", 0});
  // Failed demonstrations are not kept: plan up to 3n episodes and stop at n successes.
  const std::vector<tasks::EpisodePlan> plan = tasks::plan_episodes(task, chosen, 3 * n, a.seed);
  tasks::PoolSpec spec;
  spec.workers = a.workers > 0 ? a.workers : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  spec.record = true;
  spec.make_env = [&](int) { return tasks::make_env(task, effector, !a.no_render); };
  const tasks::ActionNoise noise = a.noise;
  spec.make_controller = [noise](int) { return tasks::with_action_noise(tasks::make_expert({true, 0, 3}), noise); };
  ProgressBar bar("demos");
  int kept = 0, tried = 0;
  int64_t steps = 0;
  tasks::run_pool(plan, spec, [&](tasks::EpisodeResult& r) {
    ++tried;
    if (r.metrics.success) {
      writer.append(*r.episode);
      ++kept;
      steps += r.episode->length();
    } else if (!a.quiet) {
      std::cerr << "\nepisode " << r.plan.index << " (" << r.plan.object << ") failed: " << r.metrics.failure << "; not kept\n";
    }
    if (!a.quiet) bar.update(static_cast<size_t>(kept), static_cast<size_t>(n), r.plan.object);
    return kept < n;
  });
  if (kept < n)
    throw Error("vtla datagen demos", "only " + std::to_string(kept) + " of " + std::to_string(n) + " demonstrations succeeded in " +
                                          std::to_string(tried) + " episodes; nothing written");
  writer.finish();
  std::cout << "demos: " << kept << " episodes (" << tried << " run), " << steps << " steps of " << task.name << " -> " << a.out
            << "\n";
}

}  // namespace

void add_datagen_demos(CLI::App& datagen) {
  auto a = std::make_shared<DemoArgs>();
  auto* c = datagen.add_subcommand("demos", "Scripted-expert demonstrations of a benchmark task (episode HDF5)");
  c->add_option("--task", a->task, "Task name (configs/tasks/<name>.yaml) or file")->capture_default_str();
  c->add_option("--n", a->n, "Successful episodes to record (default: the task's demos_per_object per training object)")->check(CLI::Range(1, 1000000));
  c->add_option("--out", a->out, "Output episode file (.h5), written atomically")->required();
  c->add_option("--seed", a->seed, "Seed: the same seed gives the same file");
  c->add_option("--objects", a->objects, "Comma-separated object ids (default: the task's training objects)");
  c->add_option("--workers", a->workers, "Worker threads, each with its own environment (default: the hardware threads)")
      ->check(CLI::Range(1, 256));
  c->add_option("--action-noise", a->noise.position_std,
                "Std [m] of a drifting offset on the executed TCP position; the expert's clean actions are recorded (DART)")
      ->check(CLI::Range(0.0, 0.1));
  c->add_option("--noise-steps", a->noise.correlation_steps, "Control steps over which the action noise decorrelates")
      ->capture_default_str()
      ->check(CLI::Range(1.0, 1e6));
  c->add_flag("--no-render", a->no_render, "Record without camera images");
  c->add_flag("--quiet", a->quiet, "No progress bar");
  c->callback([a] { demos(*a); });
}

}  // namespace vtla::cli
