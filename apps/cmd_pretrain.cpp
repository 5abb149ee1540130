// vtla pretrain vision | tactile-mae, and vtla align: the representation-learning stages that
// produce the encoders the variants' `init:` sources name (docs/representations.md). Each writes
// its weights file into --out (the weights directory) and its run (config.yaml, metrics.csv,
// loss.png, checkpoints/) into --out/runs/<stage>; --resume continues a run. Every stage runs
// data-parallel with --nproc N (local ranks) or as one rank of a torchrun job (its environment),
// as `vtla train` does.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "progress_bar.hpp"
#include "vtla/core/config_dirs.hpp"
#include "vtla/core/error.hpp"
#include "vtla/pretrain/alignment.hpp"
#include "vtla/pretrain/tactile_mae.hpp"
#include "vtla/pretrain/vision_language.hpp"
#include "vtla/train/dist_env.hpp"
#include "vtla/train/launcher.hpp"

namespace vtla::cli {

namespace {

namespace fs = std::filesystem;

struct StageArgs {
  pretrain::StageOptions options;
  std::string arch = "siglip";
  int nproc = 1;
  double dist_timeout = 60;
  bool quiet = false;
};

// configs/pretrain/<name> from the config directories, unless --config named a file.
std::string stage_config(const std::string& given, const std::string& name) {
  if (!given.empty()) return given;
  for (const auto& d : default_config_dirs())
    if (fs::is_regular_file(fs::path(d) / "pretrain" / name)) return (fs::path(d) / "pretrain" / name).string();
  throw Error("vtla pretrain", "cannot find pretrain/" + name + " in the config directories; pass --config");
}

pretrain::StageProgressFn progress_of(const StageArgs& a, std::shared_ptr<ProgressBar> bar) {
  return [quiet = a.quiet, bar](const pretrain::StageProgress& p) {
    if (quiet || !p.event.empty()) return;
    char what[160];
    std::snprintf(what, sizeof what, "loss %.4f  lr %.2e  %.1f samples/s", p.loss, p.lr, p.samples_per_s);
    bar->update(static_cast<size_t>(p.step), static_cast<size_t>(p.steps), what);
  };
}

void add_common(CLI::App* c, StageArgs& a, const std::string& data_help) {
  c->add_option("--data", a.options.data, data_help)->required();
  c->add_option("--out", a.options.out, "Weights directory: the stage's .safetensors go here, its run under runs/<stage>")
      ->required();
  c->add_option("--config", a.options.config, "Stage YAML (default: configs/pretrain/<stage>.yaml)");
  c->add_option("--scale", a.options.scale, "Scale: tiny | paper (default: the config's)");
  c->add_option("--set", a.options.overrides, "Override a config key, e.g. --set train.schedule.peak_lr=5e-4 (repeatable)");
  c->add_option("--run-dir", a.options.run_dir, "Run directory (default: <out>/runs/<stage>)");
  c->add_option("--steps", a.options.steps, "train.steps")->check(CLI::PositiveNumber);
  c->add_option("--batch", a.options.batch, "train.batch")->check(CLI::PositiveNumber);
  c->add_option("--seed", a.options.seed, "Seed of the initialisation, batches and masks (default 0)");
  c->add_option("--threads", a.options.threads, "LibTorch / BLAS threads (default: the config's runtime.threads)")
      ->check(CLI::Range(1, 256));
  c->add_flag("--resume", a.options.resume, "Continue the run from its newest complete checkpoint");
  c->add_flag("--quiet", a.quiet, "No progress bar");
}

void add_data_parallel(CLI::App* c, StageArgs& a) {
  c->add_option("--nproc", a.nproc, "Data-parallel ranks to start on this machine (default 1: this process trains alone)")
      ->check(CLI::Range(1, 256));
  c->add_option("--dist-timeout", a.dist_timeout,
                "Seconds a rank waits in a collective (rendezvous, gather, gradient all-reduce) before the job fails (default 60)")
      ->check(CLI::PositiveNumber);
}

// Reads torchrun's variables; with --nproc N > 1 starts N local ranks of this command and returns
// true once they all finished (each rank then runs the stage with its own RANK).
bool launched_ranks(StageArgs& a, const std::string& command) {
  a.options.distributed = train::distributed_from_environment();
  a.options.distributed.timeout_s = a.dist_timeout;
  if (a.nproc <= 1) return false;
  const std::string where = command + " --nproc " + std::to_string(a.nproc);
  if (a.options.distributed.enabled())
    throw Error(where, "this process is already rank " + std::to_string(a.options.distributed.rank) + " of WORLD_SIZE=" +
                           std::to_string(a.options.distributed.world) + ": start ranks either with --nproc or with torchrun's variables, not both");
  train::LaunchOptions lo;
  lo.nproc = a.nproc;
  lo.where = where;
  train::launch_local(rank_command_line(), lo);
  return true;
}

void print_retrieval(const pretrain::RetrievalScore& r) {
  std::printf("zero-shot retrieval on %lld held-out images: image->text top-1 %.2f%%, text->image top-1 %.2f%% (chance %.2f%%); "
              "image->text top-5 %.2f%% (chance %.2f%%); top-1 among 100 %.1f%% (chance %.1f%%)\n",
              static_cast<long long>(r.pairs), 100 * r.image_to_text, 100 * r.text_to_image, 100 * r.chance,
              100 * r.image_to_text_top5, 100 * r.chance_top5, 100 * r.image_to_text_100, 100 * r.chance_100);
}

}  // namespace

void add_pretrain_command(CLI::App& app) {
  auto* pre = app.add_subcommand("pretrain", "Representation learning: vision-language towers, tactile MAE (docs/representations.md)");
  pre->require_subcommand(1);

  auto v = std::make_shared<StageArgs>();
  auto* vc = pre->add_subcommand("vision", "SigLIP or CLIP vision + text towers on the rendered corpus -> <arch>_vision.safetensors");
  vc->add_option("--arch", v->arch, "siglip | clip")->check(CLI::IsMember({"siglip", "clip"}));
  add_common(vc, *v, "Vision-language corpus folder (vtla datagen vl-corpus)");
  add_data_parallel(vc, *v);
  vc->callback([v] {
    v->options.config = stage_config(v->options.config, "vision_" + v->arch + ".yaml");
    if (launched_ranks(*v, "vtla pretrain vision")) return;
    auto bar = std::make_shared<ProgressBar>("steps");
    const auto r = pretrain::pretrain_vision(v->options, v->arch, default_registry(), progress_of(*v, bar));
    if (v->options.distributed.rank != 0) return;  // rank 0 reports for the job
    std::printf("%s: steps %lld..%lld in %.0f s, last loss %.4f; %lld of %lld captions truncated to the text tower's max_length\n",
                r.vision_file.c_str(), static_cast<long long>(r.first_step), static_cast<long long>(r.steps), r.wall_s,
                r.last_loss, static_cast<long long>(r.truncated_captions), static_cast<long long>(r.captions));
    print_retrieval(r.retrieval);
  });

  auto m = std::make_shared<StageArgs>();
  auto* mc = pre->add_subcommand("tactile-mae", "Tac-ViT: a masked autoencoder on ObjTac's tactile images -> tac_vit_mae.safetensors");
  add_common(mc, *m, "ObjTac folder (vtla datagen objtac)");
  mc->add_option("--init", m->options.init, "A tower to start from (e.g. <weights>/clip_vision.safetensors, as AnyTouch starts from CLIP)");
  mc->add_option("--demos", m->options.demos, "Demonstration file (vtla datagen demos) whose tactile frames join the training frames (repeatable)");
  add_data_parallel(mc, *m);
  mc->callback([m] {
    m->options.config = stage_config(m->options.config, "tactile_mae.yaml");
    if (launched_ranks(*m, "vtla pretrain tactile-mae")) return;
    auto bar = std::make_shared<ProgressBar>("steps");
    const auto r = pretrain::pretrain_tactile_mae(m->options, default_registry(), progress_of(*m, bar));
    if (m->options.distributed.rank != 0) return;  // rank 0 reports for the job
    std::printf("%s: steps %lld..%lld in %.0f s on %lld frames (%lld of them from demonstrations; %lld held out)\n",
                r.tower_file.c_str(), static_cast<long long>(r.first_step), static_cast<long long>(r.steps), r.wall_s,
                static_cast<long long>(r.train_frames), static_cast<long long>(r.demo_frames), static_cast<long long>(r.val_frames));
    std::printf("held-out masked-patch MSE %.5f; predicting the mean patch: %.5f (%.1f%% of it)\n", r.val_loss,
                r.mean_patch_loss, 100 * r.val_loss / r.mean_patch_loss);
  });
}

void add_align_command(CLI::App& app) {
  auto a = std::make_shared<StageArgs>();
  auto* c = app.add_subcommand("align", "SA-ViT: Tac-ViT aligned with vision and language on ObjTac -> sa_vit.safetensors");
  add_common(c, *a, "ObjTac folder with two sensors (vtla datagen objtac)");
  c->add_option("--init", a->options.init, "The tower to align (default: tac_vit_mae.safetensors from the weights search)");
  add_data_parallel(c, *a);
  c->callback([a] {
    a->options.config = stage_config(a->options.config, "align.yaml");
    if (launched_ranks(*a, "vtla align")) return;
    auto bar = std::make_shared<ProgressBar>("steps");
    const auto r = pretrain::align_tactile(a->options, default_registry(), progress_of(*a, bar));
    if (a->options.distributed.rank != 0) return;  // rank 0 reports for the job
    std::printf("%s: steps %lld..%lld in %.0f s on %lld frames of %lld objects (%lld frames of %lld objects held out)\n",
                r.tower_file.c_str(), static_cast<long long>(r.first_step), static_cast<long long>(r.steps), r.wall_s,
                static_cast<long long>(r.train_frames), static_cast<long long>(r.train_objects),
                static_cast<long long>(r.val_frames), static_cast<long long>(r.val_objects));
    std::printf("held-out touch->text top-1 %.1f%% (chance %.1f%%), cross-sensor matching accuracy %.1f%%; "
                "%lld object texts truncated to the text tower's max_length\n",
                100 * r.touch_to_text, 100 * r.touch_to_text_chance, 100 * r.cross_sensor_accuracy,
                static_cast<long long>(r.truncated_texts));
  });
}

}  // namespace vtla::cli
