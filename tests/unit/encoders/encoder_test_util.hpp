#pragma once
// Small helpers shared by the encoder tests: tiny ViT blocks and observations.
#include <string>

#include <torch/types.h>

#include "vtla/core/types.hpp"

namespace vtla::test {

// A tiny encoder.vit block (image 32, patch 8, width 32, depth 2, heads 2) plus `extra` YAML lines.
inline std::string tiny_vit(const std::string& flavour, const std::string& extra = "",
                            const std::string& inputs = "[images/base, images/wrist]") {
  return "type: encoder.vit\nflavour: " + flavour + "\ninputs: " + inputs +
         "\nimage_size: 32\npatch_size: 8\nwidth: 32\ndepth: 2\nheads: 2\nmlp_dim: 64\n" + extra;
}

// images/base as uint8 [B,32,32,3], images/wrist as float [B,3,32,32], tactile/gripper as float.
inline Observation tiny_obs(int64_t B = 2, uint64_t seed = 1) {
  torch::manual_seed(seed);
  Observation obs;
  obs.images["images/base"] = torch::randint(0, 256, {B, 32, 32, 3}, torch::kByte);
  obs.images["images/wrist"] = torch::rand({B, 3, 32, 32}) * 2 - 1;
  obs.tactile["tactile/gripper"] = torch::rand({B, 3, 32, 32}) * 2 - 1;
  return obs;
}

inline double max_abs(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<double>();
}

}  // namespace vtla::test
