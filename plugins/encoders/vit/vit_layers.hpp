#pragma once
// The ViT's pieces, with parameter names chosen so that the SDK's state dict reads like HF CLIP's
// with shorter names (README.md, "Weight names"): the pre-norm transformer block (from vtla::nn)
// and SigLIP's attention-pooling (MAP) head.
#include <cstdint>
#include <memory>
#include <string>

#include <torch/nn/module.h>
#include <torch/types.h>

#include "vtla/nn/layers.hpp"
#include "vtla/nn/transformer_block.hpp"

namespace vtla::vit {

// The transformer block (norm1 -> attn -> +x, norm2 -> mlp -> +x) is vtla::nn::TransformerBlock.
using Block = nn::TransformerBlock;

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
  std::shared_ptr<nn::Mlp> mlp;
};

}  // namespace vtla::vit
