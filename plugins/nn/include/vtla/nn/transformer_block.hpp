#pragma once
// A pre-norm transformer block (norm1 -> attention -> +x, norm2 -> MLP -> +x) with CLIP's
// parameter names (shortened as in the ViT README's "Weight names"): `norm1`, `attn.{q,k,v,proj}`,
// `norm2`, `mlp.{fc1,fc2}`. The ViT, the text tower and the MAE decoder share it; the attention
// takes an optional mask so the text tower can be causal and skip padding.
#include <cstdint>
#include <memory>
#include <string>

#include <torch/nn/module.h>
#include <torch/types.h>

#include "vtla/nn/layers.hpp"

namespace vtla::nn {

// Multi-head self-attention with separate q, k, v projections and an output projection `proj`;
// scores scaled by (width/heads)^-0.5.
class SelfAttention : public torch::nn::Module {
 public:
  SelfAttention(ParamFactory& pf, int64_t width, int64_t heads);
  // x [B,N,D]; mask: bool [B,N,N] or [B,1,N,N], true = may attend, or undefined (all visible).
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& mask = {}) const;
  int64_t width, heads;
  std::shared_ptr<Linear> q, k, v, proj;
};

// fc1 -> activation (activations.hpp, by name) -> fc2.
class Mlp : public torch::nn::Module {
 public:
  Mlp(ParamFactory& pf, int64_t width, int64_t hidden, std::string activation);
  torch::Tensor forward(const torch::Tensor& x) const;
  std::string activation;
  std::shared_ptr<Linear> fc1, fc2;
};

class TransformerBlock : public torch::nn::Module {
 public:
  TransformerBlock(ParamFactory& pf, int64_t width, int64_t heads, int64_t mlp_dim, const std::string& activation,
                   double eps);
  torch::Tensor forward(const torch::Tensor& x, const torch::Tensor& mask = {}) const;
  std::shared_ptr<LayerNorm> norm1, norm2;
  std::shared_ptr<SelfAttention> attn;
  std::shared_ptr<Mlp> mlp;
};

// [B,N,D] -> [B,H,N,D/H] and back.
torch::Tensor split_heads(const torch::Tensor& x, int64_t heads);
torch::Tensor merge_heads(const torch::Tensor& x);

}  // namespace vtla::nn
