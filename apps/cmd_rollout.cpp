// vtla rollout: runs a policy on a benchmark task for N seeded episodes and writes metrics.csv and
// summary.md (docs/sim.md, "Metrics"), both atomically. A failed, diverged or erroring episode is a
// recorded failure with its reason, never an abort. Policies: `expert` (the scripted expert).
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "vtla/bench.hpp"
#include "vtla/core/error.hpp"

namespace vtla::cli {

namespace {

struct RolloutArgs {
  std::string task = "pick_place_gripper", policy, out, touch = "on", objects;
  int episodes = 10;
  uint64_t seed = 0;
  bool quiet = false;
};

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  size_t b = 0;
  while (b <= s.size()) {
    size_t e = s.find(',', b);
    if (e == std::string::npos) e = s.size();
    if (e > b) out.push_back(s.substr(b, e - b));
    b = e + 1;
  }
  return out;
}

void rollout(const RolloutArgs& a) {
  if (a.policy != "expert")
    throw Error("vtla rollout --policy", "'" + a.policy + "': only 'expert' is supported so far (learned policies: not yet)");
  const bench::TaskConfig task = bench::TaskConfig::load(bench::find_task(a.task));
  std::vector<std::string> objects;
  if (a.objects.empty()) {
    objects = task.object_names(false);
    for (const auto& o : task.object_names(true)) objects.push_back(o);
  } else {
    for (const auto& o : split(a.objects)) objects.push_back(task.object(o).name);
  }
  std::filesystem::create_directories(a.out);
  const auto env = bench::make_env(task, bench::make_effector(task, default_registry()), false);
  const bool touch = a.touch == "on";
  std::vector<bench::EpisodeMetrics> rows;
  ProgressBar bar("episodes");
  for (const auto& p : bench::plan_episodes(task, objects, a.episodes, a.seed)) {
    bench::EpisodeMetrics m;
    try {
      m = bench::run_expert_episode(*env, p.object, p.seed, p.cell, {touch, p.seed, 3});
    } catch (const std::exception& e) {
      m = bench::EpisodeMetrics{};
      m.object = p.object;
      m.failure = std::string("error: ") + e.what();
    }
    m.episode = p.index;
    rows.push_back(m);
    if (!a.quiet) bar.update(rows.size(), static_cast<size_t>(a.episodes), p.object + (m.success ? " ok" : " fail"));
  }
  bench::write_text_atomic((std::filesystem::path(a.out) / "metrics.csv").string(), bench::metrics_csv(rows));
  const std::string title = task.name + ": policy " + a.policy + " (touch " + a.touch + "), " + std::to_string(a.episodes) +
                            " episodes, seed " + std::to_string(a.seed);
  const std::string summary = bench::summary_markdown(rows, title);
  bench::write_text_atomic((std::filesystem::path(a.out) / "summary.md").string(), summary);
  std::cout << summary;
}

}  // namespace

void add_rollout_command(CLI::App& app) {
  auto a = std::make_shared<RolloutArgs>();
  auto* c = app.add_subcommand("rollout", "Run a policy on a benchmark task; write metrics.csv and summary.md");
  c->add_option("--task", a->task, "Task name (configs/tasks/<name>.yaml) or file")->capture_default_str();
  c->add_option("--policy", a->policy, "Policy: expert")->required();
  c->add_option("--episodes", a->episodes, "Episodes (objects cycle, then grid cells)")->check(CLI::Range(1, 1000000))->capture_default_str();
  c->add_option("--out", a->out, "Output directory")->required();
  c->add_option("--seed", a->seed, "Seed of the episode plan");
  c->add_option("--expert-touch", a->touch, "The expert's tactile/contact checks")->check(CLI::IsMember({"on", "off"}))->capture_default_str();
  c->add_option("--objects", a->objects, "Comma-separated object ids (default: all, training then unseen)");
  c->add_flag("--quiet", a->quiet, "No progress bar");
  c->callback([a] { rollout(*a); });
}

}  // namespace vtla::cli
