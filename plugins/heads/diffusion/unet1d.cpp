#include "unet1d.hpp"

#include <cmath>
#include <string>

#include <torch/types.h>

#include "vtla/nn/activations.hpp"

namespace vtla::dp {

namespace {
// Registers an empty container module (for PyTorch's Sequential/ModuleList index names).
std::shared_ptr<torch::nn::Module> container(torch::nn::Module& parent, const std::string& name) {
  return parent.register_module(name, std::make_shared<torch::nn::Module>());
}
}  // namespace

Conv1dBlock::Conv1dBlock(nn::ParamFactory& pf, int64_t in, int64_t out, int64_t kernel, int64_t groups) {
  auto block = container(*this, "block");
  conv_ = block->register_module("0", std::make_shared<nn::Conv1d>(pf, in, out, kernel, 1, kernel / 2));
  norm_ = block->register_module("1", std::make_shared<nn::GroupNorm>(pf, groups, out));
}

torch::Tensor Conv1dBlock::forward(const torch::Tensor& x) const {
  return nn::mish(norm_->forward(conv_->forward(x)));
}

ConditionalResidualBlock1D::ConditionalResidualBlock1D(nn::ParamFactory& pf, int64_t in, int64_t out,
                                                       int64_t cond_dim, int64_t kernel, int64_t groups)
    : out_(out) {
  auto blocks = container(*this, "blocks");
  block0_ = blocks->register_module("0", std::make_shared<Conv1dBlock>(pf, in, out, kernel, groups));
  block1_ = blocks->register_module("1", std::make_shared<Conv1dBlock>(pf, out, out, kernel, groups));
  auto cond = container(*this, "cond_encoder");  // Sequential(Mish, Linear, Rearrange)
  cond_linear_ = cond->register_module("1", std::make_shared<nn::Linear>(pf, cond_dim, 2 * out));
  if (in != out) residual_ = register_module("residual_conv", std::make_shared<nn::Conv1d>(pf, in, out, 1));
}

torch::Tensor ConditionalResidualBlock1D::forward(const torch::Tensor& x, const torch::Tensor& cond) const {
  torch::Tensor out = block0_->forward(x);
  torch::Tensor film = cond_linear_->forward(nn::mish(cond)).reshape({cond.size(0), 2, out_, 1});
  out = film.select(1, 0) * out + film.select(1, 1);
  out = block1_->forward(out);
  return out + (residual_ ? residual_->forward(x) : x);
}

torch::Tensor sinusoidal_embedding(const torch::Tensor& t, int64_t dim) {
  const int64_t half = dim / 2;
  const double scale = std::log(10000.0) / static_cast<double>(half - 1);
  torch::Tensor freqs = torch::exp(torch::arange(half, t.options().dtype(torch::kFloat)) * -scale);
  torch::Tensor args = t.to(torch::kFloat).unsqueeze(1) * freqs.unsqueeze(0);
  return torch::cat({args.sin(), args.cos()}, -1);
}

ConditionalUnet1D::ConditionalUnet1D(nn::ParamFactory& pf, const UnetConfig& cfg) : cfg_(cfg) {
  const int64_t dsed = cfg.step_embed_dim;
  auto step = container(*this, "diffusion_step_encoder");  // Sequential(PosEmb, Linear, Mish, Linear)
  step_fc1_ = step->register_module("1", std::make_shared<nn::Linear>(pf, dsed, dsed * 4));
  step_fc2_ = step->register_module("3", std::make_shared<nn::Linear>(pf, dsed * 4, dsed));
  const int64_t cond_dim = dsed + cfg.global_cond_dim;
  const int64_t k = cfg.kernel_size, g = cfg.n_groups;

  std::vector<int64_t> all{cfg.action_dim};
  all.insert(all.end(), cfg.down_dims.begin(), cfg.down_dims.end());
  const size_t levels = cfg.down_dims.size();

  auto mid = container(*this, "mid_modules");
  for (int i = 0; i < 2; ++i)
    mid_.push_back(mid->register_module(std::to_string(i), std::make_shared<ConditionalResidualBlock1D>(
                                                               pf, all.back(), all.back(), cond_dim, k, g)));

  auto down = container(*this, "down_modules");
  for (size_t i = 0; i < levels; ++i) {
    auto m = container(*down, std::to_string(i));
    const int64_t in = all[i], out = all[i + 1];
    Level lv;
    lv.res1 = m->register_module("0", std::make_shared<ConditionalResidualBlock1D>(pf, in, out, cond_dim, k, g));
    lv.res2 = m->register_module("1", std::make_shared<ConditionalResidualBlock1D>(pf, out, out, cond_dim, k, g));
    if (i + 1 < levels)  // Downsample1d: its Conv1d is `conv`
      lv.down = container(*m, "2")->register_module("conv", std::make_shared<nn::Conv1d>(pf, out, out, 3, 2, 1));
    down_.push_back(lv);
  }

  // Up levels walk reversed(in_out[1:]): (in, out) = (all[j], all[j+1]) for j = levels-1 .. 1.
  auto up = container(*this, "up_modules");
  for (size_t i = 0; i + 1 < levels; ++i) {
    auto m = container(*up, std::to_string(i));
    const size_t j = levels - 1 - i;
    const int64_t in = all[j], out = all[j + 1];
    Level lv;
    lv.res1 = m->register_module("0", std::make_shared<ConditionalResidualBlock1D>(pf, out * 2, in, cond_dim, k, g));
    lv.res2 = m->register_module("1", std::make_shared<ConditionalResidualBlock1D>(pf, in, in, cond_dim, k, g));
    lv.up = container(*m, "2")->register_module("conv", std::make_shared<nn::ConvTranspose1d>(pf, in, in, 4, 2, 1));
    up_.push_back(lv);
  }

  auto fin = container(*this, "final_conv");
  const int64_t start = cfg.down_dims.front();
  final_block_ = fin->register_module("0", std::make_shared<Conv1dBlock>(pf, start, start, k, g));
  final_conv_ = fin->register_module("1", std::make_shared<nn::Conv1d>(pf, start, cfg.action_dim, 1));
}

torch::Tensor ConditionalUnet1D::forward(const torch::Tensor& sample, const torch::Tensor& timesteps,
                                         const torch::Tensor& global_cond) const {
  torch::Tensor x = sample.transpose(1, 2);  // [B,A,H]: actions are channels, time is the conv axis
  torch::Tensor t = timesteps.expand({sample.size(0)});
  torch::Tensor cond = step_fc2_->forward(nn::mish(step_fc1_->forward(
      sinusoidal_embedding(t, cfg_.step_embed_dim).to(sample.dtype()))));
  if (global_cond.defined()) cond = torch::cat({cond, global_cond}, -1);

  std::vector<torch::Tensor> skips;
  for (const Level& lv : down_) {
    x = lv.res2->forward(lv.res1->forward(x, cond), cond);
    skips.push_back(x);
    if (lv.down) x = lv.down->forward(x);
  }
  for (const auto& m : mid_) x = m->forward(x, cond);
  for (const Level& lv : up_) {
    x = torch::cat({x, skips.back()}, 1);
    skips.pop_back();
    x = lv.up->forward(lv.res2->forward(lv.res1->forward(x, cond), cond));
  }
  x = final_conv_->forward(final_block_->forward(x));
  return x.transpose(1, 2);
}

}  // namespace vtla::dp
