// vtla datagen demos: scripted-expert demonstrations of a benchmark task, recorded in the episode
// format (docs/data.md) through the atomic EpisodeWriter.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "vtla/bench.hpp"
#include "vtla/core/error.hpp"

namespace vtla::cli {

namespace {

struct DemoArgs {
  std::string task = "pick_place_gripper", out, objects;
  int n = 0;
  uint64_t seed = 0;
  bool no_render = false, quiet = false;
};

void demos(const DemoArgs& a) {
  const bench::TaskConfig task = bench::TaskConfig::load(bench::find_task(a.task));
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
  const auto env = bench::make_env(task, bench::make_effector(task, default_registry()), !a.no_render);
  EpisodeWriter writer(a.out, {"mujoco 2.2 " + task.name + " (scripted expert)", 0});
  // Failed demonstrations are not kept: plan up to 3n episodes and stop at n successes.
  const std::vector<bench::EpisodePlan> plan = bench::plan_episodes(task, chosen, 3 * n, a.seed);
  ProgressBar bar("demos");
  int kept = 0, tried = 0;
  int64_t steps = 0;
  for (const auto& p : plan) {
    if (kept >= n) break;
    ++tried;
    Episode ep;
    try {
      const bench::EpisodeMetrics m = bench::run_expert_episode(*env, p.object, p.seed, p.cell, {true, p.seed, 3}, &ep);
      if (m.success) {
        writer.append(ep);
        ++kept;
        steps += ep.length();
      } else if (!a.quiet) {
        std::cerr << "\nepisode " << p.index << " (" << p.object << ") failed: " << m.failure << "; not kept\n";
      }
    } catch (const Error& e) {
      if (!a.quiet) std::cerr << "\nepisode " << p.index << " (" << p.object << ") failed: " << e.what() << "; not kept\n";
    }
    if (!a.quiet) bar.update(static_cast<size_t>(kept), static_cast<size_t>(n), p.object);
  }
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
  c->add_flag("--no-render", a->no_render, "Record without camera images");
  c->add_flag("--quiet", a->quiet, "No progress bar");
  c->callback([a] { demos(*a); });
}

}  // namespace vtla::cli
