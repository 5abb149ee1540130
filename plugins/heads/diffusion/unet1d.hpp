#pragma once
// Diffusion Policy's ConditionalUnet1D (FiLM conditioning), with its module names, so a DP
// checkpoint's `model.*` tensors (prefix stripped) load directly:
//   diffusion_step_encoder.{1,3}, down_modules.i.{0,1}.*, down_modules.i.2.conv (not on the last
//   level), mid_modules.{0,1}.*, up_modules.i.{0,1}.*, up_modules.i.2.conv, final_conv.{0.block.0,
//   0.block.1, 1}; a residual block has blocks.{0,1}.block.{0: Conv1d, 1: GroupNorm},
//   cond_encoder.1 (Linear) and residual_conv (1x1, only when widths differ).
#include <memory>
#include <vector>

#include <torch/nn/module.h>

#include "vtla/nn/layers.hpp"

namespace vtla::dp {

// Conv1d(k, pad k/2) -> GroupNorm -> Mish, names block.0 / block.1.
class Conv1dBlock : public torch::nn::Module {
 public:
  Conv1dBlock(nn::ParamFactory& pf, int64_t in, int64_t out, int64_t kernel, int64_t groups);
  torch::Tensor forward(const torch::Tensor& x) const;

 private:
  std::shared_ptr<nn::Conv1d> conv_;
  std::shared_ptr<nn::GroupNorm> norm_;
};

// block -> FiLM (scale, bias from Mish -> Linear(cond, 2C)) -> block, plus the residual.
class ConditionalResidualBlock1D : public torch::nn::Module {
 public:
  ConditionalResidualBlock1D(nn::ParamFactory& pf, int64_t in, int64_t out, int64_t cond_dim, int64_t kernel,
                             int64_t groups);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& cond) const;  // x [B,C,T], cond [B,cond]

 private:
  int64_t out_;
  std::shared_ptr<Conv1dBlock> block0_, block1_;
  std::shared_ptr<nn::Linear> cond_linear_;
  std::shared_ptr<nn::Conv1d> residual_;
};

struct UnetConfig {
  int64_t action_dim = 10;
  int64_t global_cond_dim = 0;
  std::vector<int64_t> down_dims{256, 512, 1024};
  int64_t kernel_size = 5;
  int64_t n_groups = 8;
  int64_t step_embed_dim = 128;
};

class ConditionalUnet1D : public torch::nn::Module {
 public:
  ConditionalUnet1D(nn::ParamFactory& pf, const UnetConfig& cfg);
  // sample [B,H,A], timesteps [B] (diffusion step indices), global_cond [B,global_cond_dim]
  // -> epsilon prediction [B,H,A].
  torch::Tensor forward(const torch::Tensor& sample, const torch::Tensor& timesteps,
                        const torch::Tensor& global_cond) const;

 private:
  struct Level {
    std::shared_ptr<ConditionalResidualBlock1D> res1, res2;
    std::shared_ptr<nn::Conv1d> down;              // Conv1d(3, stride 2, pad 1) or null
    std::shared_ptr<nn::ConvTranspose1d> up;       // ConvTranspose1d(4, stride 2, pad 1)
  };
  UnetConfig cfg_;
  std::shared_ptr<nn::Linear> step_fc1_, step_fc2_;
  std::vector<Level> down_, up_;
  std::vector<std::shared_ptr<ConditionalResidualBlock1D>> mid_;
  std::shared_ptr<Conv1dBlock> final_block_;
  std::shared_ptr<nn::Conv1d> final_conv_;
};

// DP's SinusoidalPosEmb: [sin(t f), cos(t f)], f_i = exp(-i ln(10000) / (dim/2 - 1)).
torch::Tensor sinusoidal_embedding(const torch::Tensor& t, int64_t dim);

}  // namespace vtla::dp
