#pragma once
// A training batch as the Policy reads it (docs/training.md, "Data"): the episode dataset's
// stacked samples turned into an Observation (cameras [B,H,W,3] uint8, tactile groups [B,n,3]
// newtons, state [B,S], prompts) and the action chunks [B,H,A], cameras augmented by the recipe.
// Each image's augmentation is drawn from (the step's seed, the sample's position in the global
// batch, the camera) alone, so a rank's slice of a global batch is augmented exactly as the same
// samples are in the whole batch of one process. Only the keys the policy reads are taken; a key
// the data lacks, or one whose per-step shape differs from what the policy expects, is an Error
// naming both.
#include <cstdint>
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/core/types.hpp"
#include "vtla/data/episode_dataset.hpp"
#include "vtla/export.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/train/recipe.hpp"

namespace vtla::train {

struct VTLA_API TrainBatch {
  Observation obs;
  torch::Tensor actions;  // [B, H, A] float32, in the effector's decoding frame
  int64_t size = 0;
};

// `augment` null: no augmentation (validation). One observation step gives [B, ...] tensors, more
// give [B, T, ...] (what Policy::history() > 1 reads); one augmentation draw per (sample, camera)
// serves all of a sample's steps.
// `first_position`: where the batch's first sample sits in the global batch (a rank's offset).
VTLA_API TrainBatch make_train_batch(const EpisodeBatch& batch, const std::vector<ObservationKey>& keys,
                                     const AugmentSpec* augment, uint64_t seed, int64_t first_position = 0);

// Checks, before any training, that `dataset` (file `path`) feeds every key the policy reads with
// the shape it expects, and that its actions are A wide. Errors name the file, key and shapes.
VTLA_API void check_dataset_fits(const EpisodeDataset& dataset, const std::string& path,
                                 const std::vector<ObservationKey>& keys, int64_t action_dim);

}  // namespace vtla::train
