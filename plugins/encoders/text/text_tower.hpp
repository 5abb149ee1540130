#pragma once
// The contrastive text tower of encoder.text (`depth > 0`): CLIP's text transformer over the
// token embeddings. x = embed_tokens(ids) + pos_embed; pre-norm blocks whose attention skips
// padding keys and, with `causal`, later positions (CLIP); final_norm; then pooling:
//   tokens -> every position; eot -> the last real token (CLIP pools at end-of-text: this
//   tokenizer ends a prompt with "\n"); last -> the final position of the padded sequence
//   (SigLIP's text pooling, bidirectional);
// and an optional projection without bias (CLIP's text_projection).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <torch/nn/module.h>
#include <torch/types.h>

#include "vtla/nn/layers.hpp"
#include "vtla/nn/transformer_block.hpp"

namespace vtla::text {

struct TextTowerConfig {
  int64_t width = 64, max_length = 16, depth = 0, heads = 2, mlp_dim = 0, projection = 0;
  bool causal = true;
  std::string pooling = "tokens", activation = "quick_gelu";
  double layer_norm_eps = 1e-5;
};

class TextTower : public torch::nn::Module {
 public:
  TextTower(nn::ParamFactory& pf, const TextTowerConfig& cfg);
  // Registered on the owning module so that names read `pos_embed`, `blocks.N...`, `final_norm`,
  // `proj` beside its `embed_tokens`.
  void register_into(torch::nn::Module& owner);
  // x [B,L,W] token embeddings, valid [B,L] bool -> [B, L or 1, out_width].
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& valid) const;
  int64_t out_width() const { return cfg_.projection > 0 ? cfg_.projection : cfg_.width; }

 private:
  TextTowerConfig cfg_;
  torch::Tensor pos_embed;  // [max_length, width]
  std::vector<std::shared_ptr<nn::TransformerBlock>> blocks_;
  std::shared_ptr<nn::LayerNorm> final_norm_;
  std::shared_ptr<nn::Linear> proj_;
};

}  // namespace vtla::text
