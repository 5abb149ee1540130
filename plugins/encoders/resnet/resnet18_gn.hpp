#pragma once
// ResNet-18 trunk (conv1 .. layer4, no pooling, no fc) with every BatchNorm replaced by
// GroupNorm(channels / group_size, channels), as Diffusion Policy's replace_bn_with_gn does.
// Submodule and parameter names are torchvision's (conv1, bn1, layerN.M.{conv1,bn1,conv2,bn2,
// downsample.0,downsample.1}), so a torchvision-layout GroupNorm resnet18 state dict (without fc.*)
// loads directly. `width` scales the stage widths (64 -> 64,128,256,512 as torchvision).
#include <memory>
#include <vector>

#include <torch/nn/module.h>

#include "vtla/nn/layers.hpp"

namespace vtla::dp {

class BasicBlock : public torch::nn::Module {
 public:
  BasicBlock(nn::ParamFactory& pf, int64_t in, int64_t out, int64_t stride, int64_t group_size);
  torch::Tensor forward(const torch::Tensor& x) const;

 private:
  std::shared_ptr<nn::Conv2d> conv1_, conv2_, down_conv_;
  std::shared_ptr<nn::GroupNorm> bn1_, bn2_, down_norm_;
};

class ResNet18GN : public torch::nn::Module {
 public:
  ResNet18GN(nn::ParamFactory& pf, int64_t width, int64_t group_size);
  // x [B,3,H,W] -> feature maps [B, 8*width, H/32, W/32] (rounded up).
  torch::Tensor forward(const torch::Tensor& x) const;
  int64_t out_channels() const { return 8 * width_; }

 private:
  int64_t width_;
  std::shared_ptr<nn::Conv2d> conv1_;
  std::shared_ptr<nn::GroupNorm> bn1_;
  std::vector<std::shared_ptr<BasicBlock>> blocks_;  // layer1.0, layer1.1, ..., layer4.1
};

}  // namespace vtla::dp
