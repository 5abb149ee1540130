#pragma once
// Zero-shot image-text retrieval, the measure of the vision-language stage: for each held-out
// image, is the nearest caption (cosine similarity) its own, and for each caption, is the nearest
// image its own. The corpus' captions come from templates, so two images can share a caption
// word for word: a retrieved caption (or image) whose caption text equals the query's counts as a
// hit. Chance is the expected hit rate of a uniformly random pick under that rule.
#include <cstdint>
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/export.hpp"

namespace vtla::pretrain {

struct VTLA_API RetrievalScore {
  int64_t pairs = 0;
  double image_to_text = 0, text_to_image = 0;  // top-1 hit rates among all pairs
  double chance = 0;
  double image_to_text_top5 = 0, chance_top5 = 0;  // the own caption among the 5 nearest
  // Top-1 among groups of 100 consecutive pairs (the usual small-benchmark setting; the mean over
  // the groups), and its chance.
  double image_to_text_100 = 0, chance_100 = 0;
};

// image_features, text_features [N, D] (row i of each is pair i; normalised here); captions[i] is
// pair i's caption text.
VTLA_API RetrievalScore zero_shot_retrieval(const torch::Tensor& image_features, const torch::Tensor& text_features,
                                            const std::vector<std::string>& captions);

}  // namespace vtla::pretrain
