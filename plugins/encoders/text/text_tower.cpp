#include "text_tower.hpp"

#include <torch/torch.h>

namespace vtla::text {

TextTower::TextTower(nn::ParamFactory& pf, const TextTowerConfig& cfg) : cfg_(cfg) {
  const int64_t W = cfg.width;
  pos_embed = pf.normal({cfg.max_length, W}, 0.01);  // CLIP: positional embedding std 0.01
  const int64_t hidden = cfg.mlp_dim > 0 ? cfg.mlp_dim : 4 * W;
  for (int64_t i = 0; i < cfg.depth; ++i)
    blocks_.push_back(std::make_shared<nn::TransformerBlock>(pf, W, cfg.heads, hidden, cfg.activation, cfg.layer_norm_eps));
  final_norm_ = std::make_shared<nn::LayerNorm>(pf, W, cfg.layer_norm_eps);
  if (cfg.projection > 0) proj_ = std::make_shared<nn::Linear>(pf, W, cfg.projection, /*bias=*/false);
}

void TextTower::register_into(torch::nn::Module& owner) {
  pos_embed = owner.register_parameter("pos_embed", pos_embed);
  auto list = owner.register_module("blocks", torch::nn::ModuleList());
  for (const auto& b : blocks_) list->push_back(b);
  owner.register_module("final_norm", final_norm_);
  if (proj_) owner.register_module("proj", proj_);
}

torch::Tensor TextTower::forward(const torch::Tensor& tokens, const torch::Tensor& valid) const {
  const int64_t B = tokens.size(0), L = tokens.size(1);
  torch::Tensor x = tokens + pos_embed.unsqueeze(0);
  // Query q may see key k when k is a real token and, if causal, k <= q.
  torch::Tensor mask = valid.unsqueeze(1).expand({B, L, L});
  if (cfg_.causal) mask = mask & torch::ones({L, L}, valid.options()).tril().unsqueeze(0);
  for (const auto& block : blocks_) x = block->forward(x, mask);
  x = final_norm_->forward(x);
  if (cfg_.pooling == "eot") {
    torch::Tensor last = (valid.to(torch::kLong).sum(1) - 1).clamp_min(0);  // [B]
    x = x.gather(1, last.view({B, 1, 1}).expand({B, 1, x.size(2)}));
  } else if (cfg_.pooling == "last") {
    x = x.narrow(1, L - 1, 1);
  }
  if (proj_) x = proj_->forward(x);
  return x;
}

}  // namespace vtla::text
