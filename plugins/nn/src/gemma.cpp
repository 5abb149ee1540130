#include "vtla/nn/gemma.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include <ATen/core/grad_mode.h>

#include "vtla/core/error.hpp"
#include "vtla/core/types.hpp"
#include "vtla/nn/activations.hpp"
#include "vtla/nn/attention.hpp"

namespace vtla::nn {

GemmaSizes GemmaSizes::from_config(const ConfigNode& c) {
  GemmaSizes s;
  s.width = c.at("width").as_int();
  s.mlp_dim = c.at("mlp_dim").as_int();
  s.heads = c.at("heads").as_int();
  s.kv_heads = c.at("kv_heads").as_int();
  s.head_dim = c.at("head_dim").as_int();
  s.rms_eps = c.at("rms_eps").as_float();
  s.rope_max_wavelength = c.at("rope_max_wavelength").as_float();
  return s;
}

int64_t GemmaSizes::layer_parameter_count() const {
  const int64_t q = heads * head_dim, kv = kv_heads * head_dim;
  return 2 * width + width * q + 2 * width * kv + q * width + 3 * width * mlp_dim;
}

GemmaAttentionWeights::GemmaAttentionWeights(ParamFactory& pf, const GemmaSizes& s) {
  q_proj = register_module("q_proj", std::make_shared<Linear>(pf, s.width, s.heads * s.head_dim, false));
  k_proj = register_module("k_proj", std::make_shared<Linear>(pf, s.width, s.kv_heads * s.head_dim, false));
  v_proj = register_module("v_proj", std::make_shared<Linear>(pf, s.width, s.kv_heads * s.head_dim, false));
  o_proj = register_module("o_proj", std::make_shared<Linear>(pf, s.heads * s.head_dim, s.width, false));
}

GemmaMLP::GemmaMLP(ParamFactory& pf, const GemmaSizes& s) {
  gate_proj = register_module("gate_proj", std::make_shared<Linear>(pf, s.width, s.mlp_dim, false));
  up_proj = register_module("up_proj", std::make_shared<Linear>(pf, s.width, s.mlp_dim, false));
  down_proj = register_module("down_proj", std::make_shared<Linear>(pf, s.mlp_dim, s.width, false));
}

namespace {
// Inference keeps each [tokens, mlp block] activation at or under 8 MiB. glibc serves allocations up
// to its mmap threshold (at most 32 MiB) from a heap it reuses; larger ones get fresh pages that the
// kernel zeroes on first touch. At paper scale the gate/up outputs are [560, 16384] fp32 = 37 MiB
// in each of 18 layers, and those page faults cost a fifth of each GEMM (184 -> 149 GFLOPS).
constexpr int64_t kActivationBytes = int64_t{8} << 20;
}  // namespace

torch::Tensor GemmaMLP::forward(const torch::Tensor& x) const {
  // Training keeps the plain graph (autograd needs the activations).
  if (at::GradMode::is_enabled() || gate_proj->bias.defined() || up_proj->bias.defined() || down_proj->bias.defined())
    return down_proj->forward(gelu_tanh(gate_proj->forward(x)) * up_proj->forward(x));
  const int64_t mlp = gate_proj->out_features;
  const torch::Tensor rows = x.reshape({-1, x.size(-1)});
  const int64_t bytes = rows.size(0) * mlp * static_cast<int64_t>(x.element_size());
  const int64_t blocks = std::max<int64_t>(1, (bytes + kActivationBytes - 1) / kActivationBytes);
  // Blocks of the hidden units: down(gelu(gate x) * up x) = sum_j down_j(gelu(gate_j x) * up_j x),
  // each weight block read once; the GELU and the product run in place.
  const int64_t per = blocks == 1 ? mlp : ((mlp + blocks - 1) / blocks + 63) / 64 * 64;
  torch::Tensor out;
  for (int64_t start = 0; start < mlp; start += per) {
    const int64_t n = std::min(per, mlp - start);
    torch::Tensor g = torch::linear(rows, gate_proj->weight.narrow(0, start, n));
    at::gelu_(g, "tanh");  // the kernel gelu_tanh() runs, written into g
    g.mul_(torch::linear(rows, up_proj->weight.narrow(0, start, n)));
    const torch::Tensor down = down_proj->weight.narrow(1, start, n).t();  // [n, W], a strided view
    if (out.defined()) out.addmm_(g, down);
    else out = torch::mm(g, down);
  }
  return out.reshape(x.sizes());
}

GemmaLayer::GemmaLayer(ParamFactory& pf, const GemmaSizes& s) : sizes(s) {
  if (s.width <= 0 || s.mlp_dim <= 0 || s.heads <= 0 || s.kv_heads <= 0 || s.head_dim <= 0)
    throw Error("gemma layer", "sizes must be positive (width " + std::to_string(s.width) + ", mlp_dim " +
                                   std::to_string(s.mlp_dim) + ", heads " + std::to_string(s.heads) + ", kv_heads " +
                                   std::to_string(s.kv_heads) + ", head_dim " + std::to_string(s.head_dim) + ")");
  if (s.heads % s.kv_heads != 0)
    throw Error("gemma layer", "heads (" + std::to_string(s.heads) + ") must be a multiple of kv_heads (" +
                                   std::to_string(s.kv_heads) + ")");
  if (s.head_dim % 2 != 0) throw Error("gemma layer", "head_dim must be even for RoPE, got " + std::to_string(s.head_dim));
  input_layernorm = register_module("input_layernorm", std::make_shared<RMSNorm>(pf, s.width, s.rms_eps));
  self_attn = register_module("self_attn", std::make_shared<GemmaAttentionWeights>(pf, s));
  post_attention_layernorm =
      register_module("post_attention_layernorm", std::make_shared<RMSNorm>(pf, s.width, s.rms_eps));
  mlp = register_module("mlp", std::make_shared<GemmaMLP>(pf, s));
}

namespace {
// [B,N,heads*hd] -> [B,heads,N,hd]
torch::Tensor split_heads(const torch::Tensor& x, int64_t heads, int64_t head_dim) {
  return x.reshape({x.size(0), x.size(1), heads, head_dim}).transpose(1, 2);
}
}  // namespace

GemmaQKV GemmaLayer::project(const torch::Tensor& x, const torch::Tensor& positions, bool with_query) const {
  return project(x, rope_table(positions), with_query);
}

RopeTable GemmaLayer::rope_table(const torch::Tensor& positions) const {
  return RopeTable::make(positions, sizes.head_dim, sizes.rope_max_wavelength, positions.device());
}

GemmaQKV GemmaLayer::project(const torch::Tensor& x, const RopeTable& rope, bool with_query) const {
  const torch::Tensor h = input_layernorm->forward(x);
  GemmaQKV out;
  if (with_query) out.q = rope.apply(split_heads(self_attn->q_proj->forward(h), sizes.heads, sizes.head_dim));
  out.k = rope.apply(split_heads(self_attn->k_proj->forward(h), sizes.kv_heads, sizes.head_dim));
  out.v = split_heads(self_attn->v_proj->forward(h), sizes.kv_heads, sizes.head_dim);
  return out;
}

torch::Tensor GemmaLayer::finish(const torch::Tensor& x, const torch::Tensor& attended) const {
  // [B,H,N,hd] -> [B,N,H*hd]
  torch::Tensor merged = attended.transpose(1, 2).reshape({x.size(0), x.size(1), sizes.heads * sizes.head_dim});
  torch::Tensor h = x + self_attn->o_proj->forward(merged);
  return h + mlp->forward(post_attention_layernorm->forward(h));
}

double GemmaLayer::query_scale() const { return 1.0 / std::sqrt(static_cast<double>(sizes.head_dim)); }

void GemmaLayer::freeze_after_kv() {
  for (torch::nn::Module* m : std::initializer_list<torch::nn::Module*>{
           self_attn->q_proj.get(), self_attn->o_proj.get(), post_attention_layernorm.get(), mlp.get()})
    for (auto& p : m->parameters(/*recurse=*/true)) p.set_requires_grad(false);
}

GemmaLayers::GemmaLayers(ParamFactory& pf, const GemmaSizes& s, int64_t depth) {
  if (depth <= 0) throw Error("gemma layers", "depth must be positive, got " + std::to_string(depth));
  for (int64_t i = 0; i < depth; ++i)
    items.push_back(register_module(std::to_string(i), std::make_shared<GemmaLayer>(pf, s)));
}

}  // namespace vtla::nn
