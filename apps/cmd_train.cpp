// vtla train: a variant's policy from demonstrations, with the recipe of its `train:` block
// (docs/training.md). The flags are shorthands for --set train.<key>=<value>. With --nproc N it
// starts N local ranks of the same command (data parallel); started with torchrun's environment
// (WORLD_SIZE > 1) it is one rank of a job.
#include <unistd.h>

#include <algorithm>
#include <climits>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <memory>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "vtla/core/error.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/train/batch_sampler.hpp"
#include "vtla/train/launcher.hpp"
#include "vtla/train/recipe.hpp"
#include "vtla/train/trainer.hpp"
#ifdef VTLA_WITH_SIM
#include "vtla/eval/metrics.hpp"
#include "vtla/tasks/checkpoint_rollouts.hpp"
#endif

namespace vtla::cli {

namespace {

struct TrainArgs {
  train::TrainOptions options;
  int64_t steps = 0, batch = 0, checkpoint_every = 0, log_every = 0;
  int nproc = 1;
  double dist_timeout = 60;
  bool quiet = false;
  // --eval-task: seeded rollouts of the checkpoint every --eval-every steps.
  std::string eval_task, eval_objects;
  int eval_episodes = 16, eval_workers = 1, eval_execute_horizon = 0;
};

#ifdef VTLA_WITH_SIM
// Rolls the checkpoint out on the task; keeps the episodes' rows in RUN/eval/<step>/.
double evaluate_checkpoint(const TrainArgs& a, const std::string& checkpoint, int64_t step) {
  tasks::RolloutSpec spec;
  spec.task = a.eval_task;
  spec.objects = split_list(a.eval_objects);
  spec.episodes = a.eval_episodes;
  spec.seed = a.options.seed;
  spec.workers = a.eval_workers;
  spec.threads = std::max(1, a.options.threads);
  spec.execute_horizon = a.eval_execute_horizon;
  const auto rows = tasks::rollout_checkpoint(checkpoint, spec, default_registry());
  const std::filesystem::path dir = std::filesystem::path(a.options.out) / "eval" / std::to_string(step);
  std::filesystem::create_directories(dir);
  eval::write_text_atomic((dir / "metrics.csv").string(), eval::metrics_csv(rows));
  eval::write_text_atomic((dir / "summary.md").string(),
                          eval::summary_markdown(rows, a.eval_task + ": checkpoint " + std::to_string(step) + ", " +
                                                           std::to_string(rows.size()) + " episodes, seed " +
                                                           std::to_string(spec.seed)));
  return tasks::success_rate(rows);
}
#endif
// --nproc N: the checks the config alone answers (one error, before any rank starts), then the ranks.
void launch_ranks(const TrainArgs& a) {
  const std::string where = "vtla train --nproc " + std::to_string(a.nproc);
  if (a.options.distributed.enabled())
    throw Error(where, "this process is already rank " + std::to_string(a.options.distributed.rank) + " of WORLD_SIZE=" +
                           std::to_string(a.options.distributed.world) + ": start ranks either with --nproc or with torchrun's variables, not both");
  const ConfigNode config = load_variant(a.options.variant, a.options.scale, a.options.overrides);
  const train::TrainRecipe recipe =
      train::TrainRecipe::from_config(config.has("train") ? config.at("train") : ConfigNode::map(config.loc()));
  train::BatchSampler::check_world(recipe.batch, a.nproc);
  train::LaunchOptions lo;
  lo.nproc = a.nproc;
  lo.where = where;
  train::launch_local(rank_command_line(), lo);
}

void run_train(TrainArgs a) {
  auto set = [&](const char* key, int64_t v) {
    if (v > 0) a.options.overrides.push_back(std::string("train.") + key + "=" + std::to_string(v));
  };
  set("steps", a.steps);
  set("batch", a.batch);
  set("checkpoint.every", a.checkpoint_every);
  set("log_every", a.log_every);
  if (!a.eval_task.empty()) {
#ifdef VTLA_WITH_SIM
    if (a.options.eval_every <= 0) a.options.eval_every = a.steps > 0 ? std::max<int64_t>(1, a.steps / 4) : 1000;
    a.options.evaluate = [a](const std::string& checkpoint, int64_t step) { return evaluate_checkpoint(a, checkpoint, step); };
#else
    throw Error("vtla train --eval-task", "this build has no simulator (configure with VTLA_WITH_SIM=ON)");
#endif
  } else if (a.options.eval_every > 0) {
    throw Error("vtla train --eval-every", "needs --eval-task (the task to roll the checkpoints out on)");
  }
  a.options.distributed = train::distributed_from_environment();
  a.options.distributed.timeout_s = a.dist_timeout;
  if (a.nproc > 1) return launch_ranks(a);
  const bool rank0 = a.options.distributed.rank == 0;  // only rank 0 reports
  ProgressBar bar("steps");
  const train::TrainResult r = train::train(a.options, default_registry(), [&](const train::TrainProgress& p) {
    if (a.quiet || !rank0) return;
    char what[160];
    std::snprintf(what, sizeof what, "loss %.4f  lr %.2e  %.1f samples/s", p.loss, p.lr, p.samples_per_s);
    bar.update(static_cast<size_t>(p.step), static_cast<size_t>(p.steps), what);
    if (p.event.find("success rate") != std::string::npos) std::cerr << "\nstep " << p.step << ": " << p.event << "\n";
  });
  if (!rank0) return;
  if (r.steps == r.first_step)
    std::cout << "nothing to train: the run in " << a.options.out << " already has its " << r.steps << " steps\n";
  else
    std::cout << "trained steps " << r.first_step << ".." << r.steps << " in " << r.wall_s << " s, last loss " << r.last_loss
              << "; checkpoint " << r.last_checkpoint << "\n";
}

}  // namespace

void add_train_command(CLI::App& app) {
  auto a = std::make_shared<TrainArgs>();
  auto* c = app.add_subcommand("train", "Train a variant's policy from demonstrations (docs/training.md)");
  c->add_option("variant", a->options.variant, "Variant YAML (configs/variants/<name>.yaml)")->required();
  c->add_option("--data", a->options.data, "Episode HDF5 file (vtla datagen demos); repeat for more")->required();
  c->add_option("--out", a->options.out, "Run directory: config.yaml, run.yaml, metrics.csv, loss.png, checkpoints/")->required();
  c->add_option("--scale", a->options.scale, "Scale: tiny | paper (default: the variant's)");
  c->add_option("--set", a->options.overrides, "Override a config key, e.g. --set train.schedule.peak_lr=1e-4 (repeatable)");
  c->add_option("--steps", a->steps, "train.steps")->check(CLI::PositiveNumber);
  c->add_option("--batch", a->batch, "train.batch (global)")->check(CLI::PositiveNumber);
  c->add_option("--checkpoint-every", a->checkpoint_every, "train.checkpoint.every")->check(CLI::PositiveNumber);
  c->add_option("--log-every", a->log_every, "train.log_every")->check(CLI::PositiveNumber);
  c->add_option("--seed", a->options.seed, "Seed of the split, batch order, augmentation and noise (default 0)");
  c->add_option("--threads", a->options.threads, "LibTorch / BLAS threads (per rank; default: the config's runtime.threads)")
      ->check(CLI::Range(1, 256));
  c->add_option("--nproc", a->nproc, "Data-parallel ranks to start on this machine (default 1: this process trains alone)")
      ->check(CLI::Range(1, 1024));
  c->add_option("--dist-timeout", a->dist_timeout,
                "Seconds a rank waits in a collective (rendezvous, gradient all-reduce) before the job fails (default 60)")
      ->check(CLI::PositiveNumber);
  c->add_flag("--random-init", a->options.random_init, "Fresh encoder weights instead of the blocks' init: sources");
  c->add_flag("--resume", a->options.resume, "Continue the run in --out from its newest complete checkpoint");
  c->add_option("--eval-task", a->eval_task, "Roll checkpoints out on this task (e.g. pick_place_gripper) during training");
  c->add_option("--eval-every", a->options.eval_every, "Steps between evaluations (default: a quarter of --steps, else 1000)")
      ->check(CLI::PositiveNumber);
  c->add_option("--eval-episodes", a->eval_episodes, "Seeded episodes per evaluation (default 16)")->check(CLI::PositiveNumber);
  c->add_option("--eval-objects", a->eval_objects, "Comma-separated objects (default: the task's training objects)");
  c->add_option("--eval-workers", a->eval_workers, "Environments in parallel during an evaluation (default 1)")
      ->check(CLI::Range(1, 64));
  c->add_option("--eval-execute-horizon", a->eval_execute_horizon, "Actions executed per chunk (default 0: all)")
      ->check(CLI::NonNegativeNumber);
  c->add_flag("--quiet", a->quiet, "No progress bar");
  c->callback([a] { run_train(*a); });
}

}  // namespace vtla::cli
