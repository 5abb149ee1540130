#pragma once
// What every representation-learning stage (`vtla pretrain vision`, `vtla pretrain tactile-mae`,
// `vtla align`; docs/representations.md) shares with `vtla train`: a config with a `train:` recipe
// (the trainer's TrainRecipe: optimiser, schedule, clipping, checkpoint and log intervals), a run
// directory that records it and refuses a different one on --resume, AdamW over a decay and a
// no-decay group (1-D parameters and temperatures get no weight decay, as open_clip), atomic
// step checkpoints of the stage's modules and optimiser state, metrics.csv and loss.png. The
// stage's own loop draws its batches from (seed, step), so a resumed run repeats an uninterrupted
// one. Data parallel (`--nproc N`, or torchrun's variables as `vtla train` reads them): every rank
// draws the same global batch and takes its contiguous slice (rank() * B / world() onwards), the
// gradients are averaged over the ranks before clipping, rank 0 alone writes the run directory,
// checkpoints and weights files, and the others wait for it (rank0_done). A contrastive stage
// gathers its features over the ranks (vtla/train/contrastive.hpp's gather_features, through
// group()), so its loss and gradients are the 1-process ones on the global batch.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <torch/nn/module.h>
#include <torch/optim/optimizer.h>
#include <torch/types.h>

#include "vtla/core/config.hpp"
#include "vtla/core/tensor_map.hpp"
#include "vtla/export.hpp"
#include "vtla/train/dist_env.hpp"
#include "vtla/train/metrics_log.hpp"
#include "vtla/train/recipe.hpp"

namespace vtla::train {
class DataParallel;
class ProcessGroup;
}  // namespace vtla::train

namespace vtla::pretrain {

struct VTLA_API StageOptions {
  std::string config;                  // the stage's YAML (configs/pretrain/<stage>.yaml)
  std::string scale;                   // "" = the file's
  std::vector<std::string> overrides;  // --set key=value
  std::string out;                     // weights directory: the stage writes its file(s) here
  std::string run_dir;                 // "" = <out>/runs/<stage>
  std::vector<std::string> data;       // the stage's data folders
  std::vector<std::string> demos;      // tactile-mae: demonstration files whose tactile frames join the training frames
  std::string init;                    // a weights file the trained tower starts from ("" = the stage's default)
  int64_t steps = 0, batch = 0;        // 0 = the recipe's
  uint64_t seed = 0;
  int threads = 0;                     // 0 = the config's runtime.threads
  bool resume = false;
  train::DistributedOptions distributed;  // world 1: a single process
};

struct VTLA_API StageProgress {
  int64_t step = 0, steps = 0;
  double loss = 0, lr = 0, samples_per_s = 0;
  std::string event;  // "" | "checkpoint <dir>" | "validation ..."
};
using StageProgressFn = std::function<void(const StageProgress&)>;

class VTLA_API StageRun {
 public:
  // Loads and checks the config (presets expanded, recipe parsed, --steps/--batch applied) and
  // prepares the run directory. `extra_columns` are the stage's own metrics.csv columns.
  StageRun(const StageOptions& options, std::string stage, std::vector<std::string> extra_columns,
           StageProgressFn progress = {});
  ~StageRun();

  const ConfigNode& config() const { return config_; }
  // `pretrain.<key>`; an Error naming the config file when it is absent.
  const ConfigNode& block(const std::string& key) const;
  const train::TrainRecipe& recipe() const { return recipe_; }
  const std::string& run_dir() const { return run_dir_; }
  const StageOptions& options() const { return options_; }

  // Modules whose weights the checkpoints keep, under `name.` (trainable: their parameters that
  // require a gradient are optimised; frozen ones are saved but get no optimiser state).
  void add_module(const std::string& name, std::shared_ptr<torch::nn::Module> module, bool trainable);
  // A free parameter (a temperature), trained without weight decay.
  void add_parameter(const std::string& name, torch::Tensor parameter);

  // After everything is added: writes the run record, builds the optimiser and, with --resume,
  // restores the newest checkpoint. Returns the step to start from (== recipe().steps: done).
  int64_t begin();
  // One optimiser step: learning rate for `step`, backward, clipping, step; `after` runs after the
  // optimiser (clamping a temperature). Returns the gradient norm before clipping. Errors on a
  // non-finite loss or gradient.
  double step(int64_t step, const torch::Tensor& loss, const std::function<void()>& after = {});
  // Bookkeeping after step `step` (0-based): metrics row (at log_every, the end, or when
  // val_loss >= 0), loss curve, checkpoint at its interval and at the end, progress.
  void end_step(int64_t step, double loss, double grad_norm, int64_t samples, double val_loss = -1,
                const std::vector<double>& extra = {});
  bool validating(int64_t step) const;  // step+1 is a validation step (val_every) or the last

  // The state dict of one added module, or of all ("" -> name.tensor), detached copies.
  TensorMap state(const std::string& module = "") const;

  // Data parallel. In a single process rank 0 of 1, local() is the identity and group() null.
  int rank() const noexcept { return options_.distributed.enabled() ? options_.distributed.rank : 0; }
  int world() const noexcept { return options_.distributed.enabled() ? options_.distributed.world : 1; }
  bool rank0() const noexcept { return rank() == 0; }
  // This rank's contiguous slice of a global batch (the batch is a multiple of world(), checked).
  std::vector<int64_t> local(const std::vector<int64_t>& global) const;
  std::vector<std::string> local(const std::vector<std::string>& global) const;
  train::ProcessGroup* group() const noexcept;  // after begin(); null alone
  // The mean over the ranks of a per-rank mean (the global batch's, with equal slices).
  double mean(double local_value, int64_t step);
  // Rank 0 alone did something (validation, a file): the other ranks wait here until it is done.
  void rank0_done(const std::string& what, int64_t step);

 private:
  void write_checkpoint(int64_t done);
  std::vector<torch::Tensor> all_tensors();  // parameters and buffers of every module, free parameters
  StageOptions options_;
  std::string stage_, run_dir_, config_path_;
  ConfigNode config_;
  train::TrainRecipe recipe_;
  StageProgressFn progress_;
  struct Entry {
    std::string name;
    std::shared_ptr<torch::nn::Module> module;
    bool trainable;
  };
  std::vector<Entry> modules_;
  std::vector<std::pair<std::string, torch::Tensor>> free_params_;
  std::vector<torch::Tensor> trainable_;
  std::unique_ptr<torch::optim::Optimizer> optimizer_;
  std::unique_ptr<train::MetricsLog> log_;
  std::vector<std::string> extra_columns_;
  double window_s_ = 0;
  int64_t window_samples_ = 0;
  double last_lr_ = 0;
  std::chrono::steady_clock::time_point step_started_{};
  std::unique_ptr<train::DataParallel> dp_;  // the trainer's: the group, the gradient average, rank 0's turns
};

}  // namespace vtla::pretrain
