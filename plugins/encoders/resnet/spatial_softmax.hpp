#pragma once
// Spatial-softmax keypoints (robomimic's SpatialSoftmax, used by Diffusion Policy instead of the
// global average pool): a 1x1 conv to K maps, softmax over H*W per map, and the expected image
// coordinates in [-1,1] (x along W, y along H) -> [B, 2K] as (x0, y0, x1, y1, ...). Temperature 1,
// no learned temperature. The coordinate grids are computed on the fly, so they are not in the
// state dict.
#include <memory>

#include <torch/nn/module.h>

#include "vtla/nn/layers.hpp"

namespace vtla::dp {

class SpatialSoftmax : public torch::nn::Module {
 public:
  SpatialSoftmax(nn::ParamFactory& pf, int64_t in_channels, int64_t num_keypoints);
  torch::Tensor forward(const torch::Tensor& features) const;  // [B,C,H,W] -> [B, 2K]
  int64_t num_keypoints;
  torch::Tensor weight, bias;  // the 1x1 conv: [K, C, 1, 1], [K]
};

}  // namespace vtla::dp
