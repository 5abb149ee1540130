#pragma once
// A training recipe: the `train:` block of a variant config (docs/training.md). Scale files define
// it as presets (`train_pi0`, `train_dp` in configs/scales/tiny.yaml and paper.yaml) and the
// variant families name them, so an ablation changes how it trains by YAML alone. Parsing checks
// every key against the schema below: unknown keys, wrong types and out-of-range values are
// vtla::Error with file:line; defaults are filled in. No LibTorch here.
#include <cstdint>
#include <string>
#include <vector>

#include "vtla/core/config.hpp"
#include "vtla/export.hpp"
#include "vtla/train/lr_schedule.hpp"

namespace vtla::train {

struct VTLA_API OptimizerSpec {
  std::string type = "adamw";  // adamw (decoupled weight decay) | adam (L2 added to the gradient)
  double beta1 = 0.9, beta2 = 0.999, eps = 1e-8;
  double weight_decay = 0.0;
  // Parameters whose name contains one of these get no weight decay ("norm", "bias", "embed").
  std::vector<std::string> no_decay;
};

struct VTLA_API EmaSpec {
  bool enabled = false;
  double decay = 0.99;   // the (maximum) decay
  // Diffusion Policy's warmup: decay_t = min(decay, 1 - (1 + t)^-power); 0 = always `decay`.
  double power = 0.0;
};

struct VTLA_API AugmentSpec {
  bool enabled = true;
  double crop_scale = 0.95;         // random crop to this fraction of each side, resized back
  double rotate_deg = 5.0;          // uniform rotation within +-
  double brightness = 0.3, contrast = 0.4, saturation = 0.5;  // colour jitter factors 1 +- x
  std::vector<std::string> wrist_cameras = {"images/wrist"};  // colour jitter only (no crop/rotation)
};

struct VTLA_API TrainRecipe {
  int64_t steps = 1000;
  int64_t batch = 32;         // global batch (split over ranks)
  int64_t n_obs_steps = 0;    // observation history (DP: 2); 0 = the policy's (policy.observation.history)
  OptimizerSpec optimizer;
  LrSchedule schedule;
  double clip_grad_norm = 1.0;  // global norm; 0 = no clipping
  EmaSpec ema;
  AugmentSpec augment;
  double val_fraction = 0.1;    // of the episodes (never frames), held out for validation
  int64_t val_every = 500;      // steps between validation passes (0 = never)
  int64_t val_batches = 8;
  int64_t checkpoint_every = 500;
  int64_t keep_checkpoints = 3;  // the newest K step directories are kept, plus `last`
  int64_t log_every = 50;
  int64_t loader_workers = 2;
  int64_t prefetch = 4;          // batches queued ahead of the step
  std::vector<std::string> freeze;  // state-dict prefixes frozen (no gradient, no optimiser state)

  // Parses a `train:` block (after preset expansion). Errors name file:line.
  static TrainRecipe from_config(const ConfigNode& train);
  // The block with every default filled in, as checked (what a run directory records).
  static ConfigNode checked(const ConfigNode& train);
};

}  // namespace vtla::train
