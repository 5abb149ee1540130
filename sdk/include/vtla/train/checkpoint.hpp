#pragma once
// Training checkpoints (docs/training.md, "Checkpoints"). RUN_DIR/checkpoints/<step>/ is a policy
// directory Policy::load and `vtla rollout --policy` accept (config.yaml, weights.safetensors:
// the EMA weights when the recipe keeps an EMA, norm_stats.safetensors, assets/), plus what
// resuming needs: raw_weights.safetensors (the weights the optimiser updates), optimizer.pt
// (LibTorch's archive of the optimiser state) and trainer_state.yaml (the step; batch order and
// random draws are functions of the step and the seed). It is written into a temp directory
// beside it and renamed into place (exchanged with an existing folder of the same step), so a crash
// leaves either the whole checkpoint or none; pruned folders are renamed away before removal; `last`
// is a symlink to the newest, replaced atomically; only the newest `keep` are kept.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <torch/optim/optimizer.h>

#include "vtla/export.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/train/ema.hpp"

namespace vtla::train {

// The atomic step-directory protocol every checkpoint writer shares (this one and the
// representation-learning stages): `fill(tmp)` writes the files into an empty temp directory
// beside RUN_DIR/checkpoints/<step>, which is renamed into place; `last` is re-pointed; the newest
// `keep` step directories are kept. Returns the step directory.
VTLA_API std::string write_step_dir(const std::string& run_dir, int64_t step,
                                    const std::function<void(const std::string&)>& fill, int64_t keep);
// The highest step directory of a run holding every one of `required_files`, or nullopt.
VTLA_API std::optional<std::string> latest_step_dir(const std::string& run_dir,
                                                    const std::vector<std::string>& required_files);

// Writes checkpoint `step` of `policy` (its raw weights stay in place; `ema` may be null).
VTLA_API std::string write_checkpoint(const std::string& run_dir, int64_t step, Policy& policy, const Ema* ema,
                                      torch::optim::Optimizer& optimizer, int64_t keep);

// The newest complete checkpoint directory of a run (its highest complete step directory; `last`
// may lag it by one after a kill), or nullopt when there is none.
VTLA_API std::optional<std::string> latest_checkpoint(const std::string& run_dir);

// Removes what killed writers left in RUN_DIR/checkpoints: `.tmp-<step>-<pid>` directories (also
// Policy::save's `..tmp-...` inside them and folders pruned half-way) and `.last-<pid>` links (the
// trainer calls it before its first step; one trainer owns a run).
// Returns how many it removed.
VTLA_API int remove_stale_temporaries(const std::string& run_dir);

// Restores raw weights, EMA averages and optimiser state from a checkpoint; returns its step.
// Errors name the file.
VTLA_API int64_t read_checkpoint(const std::string& dir, Policy& policy, Ema* ema, torch::optim::Optimizer& optimizer);

}  // namespace vtla::train
