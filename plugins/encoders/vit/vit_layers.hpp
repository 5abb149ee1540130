#pragma once
// The ViT's pieces, with parameter names chosen so that the SDK's state dict reads like HF CLIP's
// with shorter names (README.md, "Weight names"): a pre-norm transformer block
// (norm1 -> attn -> +x, norm2 -> mlp -> +x) and SigLIP's attention-pooling (MAP) head.
#include <cstdint>
#include <memory>
#include <string>

#include <torch/nn/module.h>
#include <torch/types.h>

#include "vtla/nn/layers.hpp"

namespace vtla::vit {

// Multi-head self-attention with separate q, k, v projections and an output projection `proj`.
class SelfAttention : public torch::nn::Module {
 public:
  SelfAttention(nn::ParamFactory& pf, int64_t width, int64_t heads);
  torch::Tensor forward(const torch::Tensor& x) const;  // [B,N,D] -> [B,N,D]
  int64_t width, heads;
  std::shared_ptr<nn::Linear> q, k, v, proj;
};

// fc1 -> activation -> fc2.
class Mlp : public torch::nn::Module {
 public:
  Mlp(nn::ParamFactory& pf, int64_t width, int64_t hidden, std::string activation);
  torch::Tensor forward(const torch::Tensor& x) const;
  std::string activation;
  std::shared_ptr<nn::Linear> fc1, fc2;
};

class Block : public torch::nn::Module {
 public:
  Block(nn::ParamFactory& pf, int64_t width, int64_t heads, int64_t mlp_dim, const std::string& activation,
        double eps);
  torch::Tensor forward(const torch::Tensor& x) const;
  std::shared_ptr<nn::LayerNorm> norm1, norm2;
  std::shared_ptr<SelfAttention> attn;
  std::shared_ptr<Mlp> mlp;
};

// torch.nn.MultiheadAttention's parameters (fused in_proj_weight [3D,D], in_proj_bias [3D],
// out_proj), as HF SigLIP's head stores them; used with a learned query (the probe).
class PoolingAttention : public torch::nn::Module {
 public:
  PoolingAttention(nn::ParamFactory& pf, int64_t width, int64_t heads);
  torch::Tensor forward(const torch::Tensor& query, const torch::Tensor& x) const;  // [B,Q,D], [B,N,D]
  int64_t width, heads;
  torch::Tensor in_proj_weight, in_proj_bias;
  std::shared_ptr<nn::Linear> out_proj;
};

// HF SiglipMultiheadAttentionPoolingHead: h = attn(probe, x); h = h + mlp(layernorm(h)) -> [B,1,D].
class MapHead : public torch::nn::Module {
 public:
  MapHead(nn::ParamFactory& pf, int64_t width, int64_t heads, int64_t mlp_dim, const std::string& activation,
          double eps);
  torch::Tensor forward(const torch::Tensor& x) const;
  torch::Tensor probe;  // [1,1,D]
  std::shared_ptr<PoolingAttention> attention;
  std::shared_ptr<nn::LayerNorm> layernorm;
  std::shared_ptr<Mlp> mlp;
};

}  // namespace vtla::vit
