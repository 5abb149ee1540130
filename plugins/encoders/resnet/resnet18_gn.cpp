#include "resnet18_gn.hpp"

#include <string>

#include <torch/types.h>

namespace vtla::dp {

namespace {
std::shared_ptr<nn::GroupNorm> group_norm(nn::ParamFactory& pf, int64_t channels, int64_t group_size) {
  return std::make_shared<nn::GroupNorm>(pf, channels / group_size, channels);
}
}  // namespace

BasicBlock::BasicBlock(nn::ParamFactory& pf, int64_t in, int64_t out, int64_t stride, int64_t group_size) {
  conv1_ = register_module("conv1", std::make_shared<nn::Conv2d>(pf, in, out, 3, stride, 1, false));
  bn1_ = register_module("bn1", group_norm(pf, out, group_size));
  conv2_ = register_module("conv2", std::make_shared<nn::Conv2d>(pf, out, out, 3, 1, 1, false));
  bn2_ = register_module("bn2", group_norm(pf, out, group_size));
  if (stride != 1 || in != out) {
    // torchvision's downsample = Sequential(conv1x1(stride), norm): children "0" and "1".
    auto down = register_module("downsample", std::make_shared<torch::nn::Module>());
    down_conv_ = down->register_module("0", std::make_shared<nn::Conv2d>(pf, in, out, 1, stride, 0, false));
    down_norm_ = down->register_module("1", group_norm(pf, out, group_size));
  }
}

torch::Tensor BasicBlock::forward(const torch::Tensor& x) const {
  torch::Tensor y = torch::relu(bn1_->forward(conv1_->forward(x)));
  y = bn2_->forward(conv2_->forward(y));
  torch::Tensor identity = down_conv_ ? down_norm_->forward(down_conv_->forward(x)) : x;
  return torch::relu(y + identity);
}

ResNet18GN::ResNet18GN(nn::ParamFactory& pf, int64_t width, int64_t group_size) : width_(width) {
  conv1_ = register_module("conv1", std::make_shared<nn::Conv2d>(pf, 3, width, 7, 2, 3, false));
  bn1_ = register_module("bn1", group_norm(pf, width, group_size));
  int64_t in = width;
  for (int stage = 0; stage < 4; ++stage) {
    const int64_t out = width << stage;
    auto layer = register_module("layer" + std::to_string(stage + 1), std::make_shared<torch::nn::Module>());
    for (int b = 0; b < 2; ++b) {
      const int64_t stride = (stage > 0 && b == 0) ? 2 : 1;
      blocks_.push_back(layer->register_module(std::to_string(b),
                                               std::make_shared<BasicBlock>(pf, in, out, stride, group_size)));
      in = out;
    }
  }
}

torch::Tensor ResNet18GN::forward(const torch::Tensor& x) const {
  torch::Tensor y = torch::relu(bn1_->forward(conv1_->forward(x)));
  y = torch::max_pool2d(y, {3, 3}, {2, 2}, {1, 1});
  for (const auto& block : blocks_) y = block->forward(y);
  return y;
}

}  // namespace vtla::dp
