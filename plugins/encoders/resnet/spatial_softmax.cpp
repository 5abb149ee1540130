#include "spatial_softmax.hpp"

#include <cmath>

#include <torch/types.h>

namespace vtla::dp {

SpatialSoftmax::SpatialSoftmax(nn::ParamFactory& pf, int64_t in_channels, int64_t k) : num_keypoints(k) {
  // PyTorch's Conv2d default init: U(+-1/sqrt(fan_in)) for weight and bias.
  const double bound = 1.0 / std::sqrt(static_cast<double>(in_channels));
  weight = register_parameter("weight", pf.uniform({k, in_channels, 1, 1}, bound));
  bias = register_parameter("bias", pf.uniform({k}, bound));
}

torch::Tensor SpatialSoftmax::forward(const torch::Tensor& features) const {
  torch::Tensor maps = torch::conv2d(features, weight, bias);
  const int64_t b = maps.size(0), h = maps.size(2), w = maps.size(3);
  torch::Tensor attention = torch::softmax(maps.reshape({b * num_keypoints, h * w}), -1);
  auto opts = attention.options();
  // meshgrid(linspace(-1,1,W), linspace(-1,1,H)) in numpy's "xy" indexing, flattened row-major.
  torch::Tensor pos_x = torch::linspace(-1.0, 1.0, w, opts).repeat({h});
  torch::Tensor pos_y = torch::linspace(-1.0, 1.0, h, opts).repeat_interleave(w);
  torch::Tensor ex = (attention * pos_x).sum(-1, /*keepdim=*/true);
  torch::Tensor ey = (attention * pos_y).sum(-1, /*keepdim=*/true);
  return torch::cat({ex, ey}, 1).reshape({b, 2 * num_keypoints});
}

}  // namespace vtla::dp
