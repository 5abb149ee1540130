// vtla train: a variant's policy from demonstrations, with the recipe of its `train:` block
// (docs/training.md). The flags are shorthands for --set train.<key>=<value>.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "vtla/train/trainer.hpp"

namespace vtla::cli {

namespace {

struct TrainArgs {
  train::TrainOptions options;
  int64_t steps = 0, batch = 0, checkpoint_every = 0, log_every = 0;
  bool quiet = false;
};

void run_train(TrainArgs a) {
  auto set = [&](const char* key, int64_t v) {
    if (v > 0) a.options.overrides.push_back(std::string("train.") + key + "=" + std::to_string(v));
  };
  set("steps", a.steps);
  set("batch", a.batch);
  set("checkpoint.every", a.checkpoint_every);
  set("log_every", a.log_every);
  ProgressBar bar("steps");
  const train::TrainResult r = train::train(a.options, default_registry(), [&](const train::TrainProgress& p) {
    if (a.quiet) return;
    char what[160];
    std::snprintf(what, sizeof what, "loss %.4f  lr %.2e  %.1f samples/s", p.loss, p.lr, p.samples_per_s);
    bar.update(static_cast<size_t>(p.step), static_cast<size_t>(p.steps), what);
  });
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
  c->add_option("--threads", a->options.threads, "LibTorch / BLAS threads (default: the config's runtime.threads)")
      ->check(CLI::Range(1, 256));
  c->add_flag("--random-init", a->options.random_init, "Fresh encoder weights instead of the blocks' init: sources");
  c->add_flag("--resume", a->options.resume, "Continue the run in --out from its newest complete checkpoint");
  c->add_flag("--quiet", a->quiet, "No progress bar");
  c->callback([a] { run_train(*a); });
}

}  // namespace vtla::cli
