#pragma once
// One Gemma decoder layer as pi0 uses it, split where pi0 needs to split it: the backbone and the
// action expert are two Gemma streams whose Q/K/V are attended jointly, so a layer exposes
//   project(x, positions)  -> q, k, v of a token block (input RMSNorm, projections, RoPE on q and k)
//   finish(x, attended)    -> x + o_proj(attended), then + mlp(post_attention_layernorm(.))
// and the caller does the (joint, masked) attention in between with nn::attention.
// Weights are named as lerobot / HF Gemma names them: input_layernorm.weight,
// self_attn.{q,k,v,o}_proj.weight (no bias), post_attention_layernorm.weight,
// mlp.{gate,up,down}_proj.weight; RMSNorm stores w of (1 + w). FFN is GeGLU with tanh GELU.
#include <cstdint>
#include <memory>
#include <vector>

#include <torch/nn/module.h>
#include <torch/types.h>

#include "vtla/core/config.hpp"
#include "vtla/nn/attention_plan.hpp"
#include "vtla/nn/layers.hpp"
#include "vtla/nn/param_factory.hpp"

namespace vtla::nn {

struct GemmaSizes {
  int64_t width = 0;     // residual stream width W
  int64_t mlp_dim = 0;   // GeGLU hidden width
  int64_t heads = 0;     // query heads H
  int64_t kv_heads = 1;  // key/value heads (1 = multi-query); heads % kv_heads == 0
  int64_t head_dim = 0;  // hd (even, for RoPE)
  double rms_eps = 1e-6;
  double rope_max_wavelength = 10000.0;
  // Parameters of one layer: 2 norms + q, k, v, o + gate, up, down.
  int64_t layer_parameter_count() const;
  // From a checked plugin block with the keys width, mlp_dim, heads, kv_heads, head_dim, rms_eps,
  // rope_max_wavelength (the backbone's and the action expert's schemas share them).
  static GemmaSizes from_config(const ConfigNode& block);
};

class GemmaAttentionWeights : public torch::nn::Module {
 public:
  GemmaAttentionWeights(ParamFactory& pf, const GemmaSizes& s);
  std::shared_ptr<Linear> q_proj, k_proj, v_proj, o_proj;  // [H*hd,W], [Hkv*hd,W] x2, [W,H*hd]
};

class GemmaMLP : public torch::nn::Module {
 public:
  GemmaMLP(ParamFactory& pf, const GemmaSizes& s);
  torch::Tensor forward(const torch::Tensor& x) const;  // down(gelu_tanh(gate(x)) * up(x))
  std::shared_ptr<Linear> gate_proj, up_proj, down_proj;
};

// q [B,H,N,hd] (RoPE applied, not yet scaled), k/v [B,Hkv,N,hd] (RoPE on k).
struct GemmaQKV {
  torch::Tensor q, k, v;
};

class GemmaLayer : public torch::nn::Module {
 public:
  GemmaLayer(ParamFactory& pf, const GemmaSizes& s);

  // x [B,N,W], positions [B,N] (int). Without `with_query` q stays undefined (the backbone's last
  // layer only contributes keys and values).
  GemmaQKV project(const torch::Tensor& x, const torch::Tensor& positions, bool with_query = true) const;
  // The same with the positions' RoPE table made once (nn::RopeTable::make(positions, head_dim, ...)).
  GemmaQKV project(const torch::Tensor& x, const RopeTable& rope, bool with_query = true) const;
  // The RoPE table project() uses for positions [B,N].
  RopeTable rope_table(const torch::Tensor& positions) const;
  // Residual update from the attended values [B,H,N,hd] of this block's queries.
  torch::Tensor finish(const torch::Tensor& x, const torch::Tensor& attended) const;
  // Softmax scale of the queries: head_dim^-0.5.
  double query_scale() const;
  // The parameters only finish() and the query use (q_proj, o_proj, post_attention_layernorm, mlp).
  void freeze_after_kv();

  GemmaSizes sizes;
  std::shared_ptr<RMSNorm> input_layernorm, post_attention_layernorm;
  std::shared_ptr<GemmaAttentionWeights> self_attn;
  std::shared_ptr<GemmaMLP> mlp;
};

// `depth` layers registered as children "0", "1", ... (a parent registers this as "layers", giving
// the checkpoint names layers.N.*).
class GemmaLayers : public torch::nn::Module {
 public:
  GemmaLayers(ParamFactory& pf, const GemmaSizes& s, int64_t depth);
  int64_t depth() const { return static_cast<int64_t>(items.size()); }
  const GemmaLayer& operator[](int64_t i) const { return *items[static_cast<size_t>(i)]; }
  std::vector<std::shared_ptr<GemmaLayer>> items;
};

}  // namespace vtla::nn
