#include "vtla/pretrain/mae.hpp"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

#include <cmath>

#include "vtla/core/error.hpp"
#include "vtla/core/types.hpp"
#include "vtla/nn/layers.hpp"
#include "vtla/nn/param_factory.hpp"
#include "vtla/nn/transformer_block.hpp"

namespace vtla::pretrain {

torch::Tensor patchify(const torch::Tensor& images, int64_t patch) {
  const int64_t B = images.size(0), C = images.size(1), S = images.size(2), g = S / patch;
  if (images.dim() != 4 || images.size(3) != S || S % patch != 0)
    throw Error("patchify", "expected [B,C,S,S] images with S a multiple of " + std::to_string(patch) + ", got " +
                                shape_string(shape_of(images)));
  return images.reshape({B, C, g, patch, g, patch}).permute({0, 2, 4, 3, 5, 1}).reshape({B, g * g, patch * patch * C});
}

PatchMasking random_masking(int64_t batch, int64_t patches, double mask_ratio, uint64_t seed) {
  const int64_t keep = std::max<int64_t>(1, static_cast<int64_t>(std::llround(patches * (1.0 - mask_ratio))));
  torch::Generator gen = at::detail::createCPUGenerator(seed);
  const torch::Tensor noise = torch::rand({batch, patches}, gen);
  const torch::Tensor order = noise.argsort(/*dim=*/static_cast<int64_t>(1));
  PatchMasking m;
  m.keep = order.narrow(1, 0, keep).contiguous();
  m.removed = torch::ones({batch, patches}).scatter(1, m.keep, 0.0);
  return m;
}

torch::Tensor sincos_positions_2d(int64_t dim, int64_t grid) {
  if (dim % 4 != 0) throw Error("sincos_positions_2d", "dim " + std::to_string(dim) + " is not a multiple of 4");
  const int64_t q = dim / 4;
  const torch::Tensor omega = torch::pow(10000.0, -torch::arange(q, torch::kFloat64) / static_cast<double>(q));
  const torch::Tensor coord = torch::arange(grid, torch::kFloat64);
  const torch::Tensor rows = coord.repeat_interleave(grid), cols = coord.repeat({grid});
  auto one = [&](const torch::Tensor& p) {
    const torch::Tensor a = p.unsqueeze(1) * omega.unsqueeze(0);
    return torch::cat({a.sin(), a.cos()}, 1);
  };
  return torch::cat({one(cols), one(rows)}, 1).to(torch::kFloat);
}

struct MaeDecoder::Parts {
  std::shared_ptr<nn::Linear> embed, predict;
  torch::Tensor mask_token, positions;
  std::vector<std::shared_ptr<nn::TransformerBlock>> blocks;
  std::shared_ptr<nn::LayerNorm> norm;
};

MaeDecoder::MaeDecoder(const MaeDecoderConfig& c, const BuildOptions& build) : cfg_(c), parts_(std::make_shared<Parts>()) {
  nn::ParamFactory pf(build);
  Parts& p = *parts_;
  p.embed = register_module("embed", std::make_shared<nn::Linear>(pf, c.encoder_width, c.width));
  p.mask_token = register_parameter("mask_token", pf.normal({c.width}, 0.02));
  p.positions = register_buffer("positions", sincos_positions_2d(c.width, c.grid));
  auto list = register_module("blocks", torch::nn::ModuleList());
  for (int64_t i = 0; i < c.depth; ++i) {
    p.blocks.push_back(std::make_shared<nn::TransformerBlock>(pf, c.width, c.heads, c.mlp_dim > 0 ? c.mlp_dim : 4 * c.width,
                                                              "gelu", 1e-6));
    list->push_back(p.blocks.back());
  }
  p.norm = register_module("norm", std::make_shared<nn::LayerNorm>(pf, c.width, 1e-6));
  p.predict = register_module("predict", std::make_shared<nn::Linear>(pf, c.width, c.patch * c.patch * 3));
}

torch::Tensor MaeDecoder::forward(const torch::Tensor& tokens, const torch::Tensor& keep, int64_t prefix) const {
  const Parts& p = *parts_;
  const int64_t B = tokens.size(0), N = cfg_.grid * cfg_.grid, K = keep.size(1), W = cfg_.width;
  if (tokens.size(1) != prefix + K)
    throw Error("MaeDecoder", "expected " + std::to_string(prefix + K) + " tokens (prefix " + std::to_string(prefix) +
                                  " + " + std::to_string(K) + " visible patches), got " + shape_string(shape_of(tokens)));
  const torch::Tensor x = p.embed->forward(tokens);
  torch::Tensor full = p.mask_token.view({1, 1, W}).expand({B, N, W}).clone();
  full = full.scatter(1, keep.unsqueeze(-1).expand({B, K, W}), x.narrow(1, prefix, K));
  full = full + p.positions.unsqueeze(0);
  torch::Tensor seq = torch::cat({x.narrow(1, 0, prefix), full}, 1);
  for (const auto& b : p.blocks) seq = b->forward(seq);
  return p.predict->forward(p.norm->forward(seq.narrow(1, prefix, N)));
}

torch::Tensor masked_patch_mse(const torch::Tensor& predicted, const torch::Tensor& target, const torch::Tensor& removed) {
  const torch::Tensor per_patch = (predicted - target).pow(2).mean(-1);
  return (per_patch * removed).sum() / removed.sum().clamp_min(1.0);
}

}  // namespace vtla::pretrain
