// vtla eval offline: a trained policy's chunks on recorded frames against the demonstrated ones,
// per object (offline_eval.hpp), with a trajectory figure per object.
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "vtla/eval/metrics.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/policy/threading.hpp"
#include "vtla/train/offline_eval.hpp"

namespace fs = std::filesystem;

namespace vtla::cli {

namespace {

struct OfflineArgs {
  std::string checkpoint, out;
  train::OfflineEvalOptions options;
  int threads = 0;
  bool quiet = false;
};

void run_offline(const OfflineArgs& a) {
  Policy policy = Policy::load(a.checkpoint, default_registry());
  if (a.threads > 0) set_threads(a.threads);
  ProgressBar bar("frames");
  const train::OfflineEvalResult r = train::evaluate_offline(policy, a.options, [&](size_t done, size_t total) {
    if (!a.quiet) bar.update(done, total, "");
  });
  fs::create_directories(fs::path(a.out) / "plots");
  const std::string title = "Offline validation: " + fs::path(a.checkpoint).lexically_normal().string();
  const std::string md = train::offline_markdown(r, title);
  eval::write_text_atomic((fs::path(a.out) / "offline.md").string(), md);
  eval::write_text_atomic((fs::path(a.out) / "offline.csv").string(), train::offline_csv(r));
  for (const auto& t : r.trajectories) train::write_offline_plot(t, (fs::path(a.out) / "plots" / (t.object + ".png")).string());
  std::cout << md << "wrote " << a.out << "/offline.md, offline.csv, plots/ (" << r.trajectories.size() << " figures)\n";
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto* eval = app.add_subcommand("eval", "Evaluate trained policies");
  eval->require_subcommand(1);
  auto a = std::make_shared<OfflineArgs>();
  auto* c = eval->add_subcommand("offline", "Offline MSE of predicted vs demonstrated chunks, per object, with trajectory PNGs");
  c->add_option("checkpoint", a->checkpoint, "Checkpoint directory (RUN/checkpoints/last) or saved policy")->required();
  c->add_option("--data", a->options.data, "Held-out episode file (vtla datagen demos); repeat for more")->required();
  c->add_option("--out", a->out, "Output directory: offline.md, offline.csv, plots/<object>.png")->required();
  c->add_option("--stride", a->options.stride, "Evaluate every N-th frame of each demo (default 5)")->check(CLI::PositiveNumber);
  c->add_option("--max-demos", a->options.max_demos, "The first N demos of each file (default: all)")->check(CLI::NonNegativeNumber);
  c->add_option("--batch", a->options.batch, "Frames per forward pass (default 32)")->check(CLI::PositiveNumber);
  c->add_option("--flow-steps", a->options.flow_steps, "Flow/diffusion steps (default: the head's)")->check(CLI::NonNegativeNumber);
  c->add_option("--seed", a->options.seed, "Sampling noise seed (default 0)");
  c->add_option("--threads", a->threads, "LibTorch / BLAS threads")->check(CLI::Range(1, 256));
  c->add_flag("--quiet", a->quiet, "No progress bar");
  c->callback([a] { run_offline(*a); });
}

}  // namespace vtla::cli
