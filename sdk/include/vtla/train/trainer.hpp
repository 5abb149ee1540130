#pragma once
// `vtla train` as a library call (docs/training.md): a variant and its `train:` recipe, episode
// files, a run directory. It splits the demos by episode, re-bases chunks into the policy's
// decoding frame, computes normalisation statistics on the training split, trains with the
// recipe's optimiser, schedule, clipping, EMA and augmentation, logs metrics.csv and a loss
// curve, validates, and writes atomic checkpoints that `resume` continues exactly: every random
// draw and the batch order are functions of (seed, step), so a resumed run repeats the losses and
// weights of an uninterrupted one bit for bit at one thread. With `distributed` set (torchrun's
// environment, `vtla train --nproc N`) the process is one rank of a data-parallel job: it trains
// on its slice of every global batch with gradients averaged over the ranks, and only rank 0
// writes into the run directory.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "vtla/export.hpp"
#include "vtla/train/dist_env.hpp"

namespace vtla {
class PluginRegistry;
}

namespace vtla::train {

struct VTLA_API TrainOptions {
  std::string variant;                 // variant YAML
  std::vector<std::string> data;       // episode HDF5 files
  std::string out;                     // run directory
  std::string scale;                   // "" = the variant's
  std::vector<std::string> overrides;  // --set key=value (train.steps=..., policy...)
  uint64_t seed = 0;
  int threads = 0;                     // 0 = the config's runtime.threads
  bool random_init = false;            // fresh encoder weights instead of the `init:` sources
  bool resume = false;
  // In-training evaluation: every `eval_every` steps (and at the last step) a checkpoint is
  // written and `evaluate(checkpoint_dir, step)` returns a success rate in [0, 1], logged in
  // metrics.csv as eval_success_rate. The CLI's --eval-task passes seeded benchmark rollouts
  // (tasks/checkpoint_rollouts.hpp); the trainer itself knows no simulator.
  int64_t eval_every = 0;
  std::function<double(const std::string& checkpoint, int64_t step)> evaluate;
  DistributedOptions distributed;      // world 1: a single process
};

// What the trainer reports as it goes (the CLI's progress bar).
struct VTLA_API TrainProgress {
  int64_t step = 0, steps = 0;  // steps done, of the run's total
  double loss = 0, lr = 0, samples_per_s = 0;
  std::string event;            // "" | "checkpoint <dir>" | "checkpoint <dir>, success rate <sr>"
};

struct VTLA_API TrainResult {
  int64_t first_step = 0, steps = 0;  // where this call started (a resume) and ended
  double last_loss = 0;
  std::string last_checkpoint;
  double wall_s = 0;
};

VTLA_API TrainResult train(const TrainOptions& options, PluginRegistry& registry,
                           const std::function<void(const TrainProgress&)>& on_progress = {});

}  // namespace vtla::train
