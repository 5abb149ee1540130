#include "vit_layers.hpp"

#include <cmath>

#include <torch/torch.h>

#include "vtla/nn/activations.hpp"
#include "vtla/nn/attention.hpp"

namespace vtla::vit {

namespace {
// [B,N,D] -> [B,H,N,D/H]
torch::Tensor split_heads(const torch::Tensor& x, int64_t heads) {
  return x.reshape({x.size(0), x.size(1), heads, x.size(2) / heads}).transpose(1, 2);
}
torch::Tensor merge_heads(const torch::Tensor& x) {
  return x.transpose(1, 2).reshape({x.size(0), x.size(2), x.size(1) * x.size(3)});
}
double head_scale(int64_t width, int64_t heads) { return 1.0 / std::sqrt(static_cast<double>(width / heads)); }
}  // namespace

SelfAttention::SelfAttention(nn::ParamFactory& pf, int64_t w, int64_t h) : width(w), heads(h) {
  q = register_module("q", std::make_shared<nn::Linear>(pf, w, w));
  k = register_module("k", std::make_shared<nn::Linear>(pf, w, w));
  v = register_module("v", std::make_shared<nn::Linear>(pf, w, w));
  proj = register_module("proj", std::make_shared<nn::Linear>(pf, w, w));
}

torch::Tensor SelfAttention::forward(const torch::Tensor& x) const {
  torch::Tensor out = nn::attention(split_heads(q->forward(x), heads), split_heads(k->forward(x), heads),
                                    split_heads(v->forward(x), heads), {}, head_scale(width, heads));
  return proj->forward(merge_heads(out));
}

Mlp::Mlp(nn::ParamFactory& pf, int64_t w, int64_t hidden, std::string act) : activation(std::move(act)) {
  fc1 = register_module("fc1", std::make_shared<nn::Linear>(pf, w, hidden));
  fc2 = register_module("fc2", std::make_shared<nn::Linear>(pf, hidden, w));
}

torch::Tensor Mlp::forward(const torch::Tensor& x) const {
  return fc2->forward(nn::activate(activation, fc1->forward(x)));
}

Block::Block(nn::ParamFactory& pf, int64_t w, int64_t h, int64_t mlp_dim, const std::string& act, double eps) {
  norm1 = register_module("norm1", std::make_shared<nn::LayerNorm>(pf, w, eps));
  attn = register_module("attn", std::make_shared<SelfAttention>(pf, w, h));
  norm2 = register_module("norm2", std::make_shared<nn::LayerNorm>(pf, w, eps));
  mlp = register_module("mlp", std::make_shared<Mlp>(pf, w, mlp_dim, act));
}

torch::Tensor Block::forward(const torch::Tensor& x) const {
  torch::Tensor h = x + attn->forward(norm1->forward(x));
  return h + mlp->forward(norm2->forward(h));
}

PoolingAttention::PoolingAttention(nn::ParamFactory& pf, int64_t w, int64_t h) : width(w), heads(h) {
  // nn.MultiheadAttention: xavier_uniform in_proj, zero biases.
  in_proj_weight = register_parameter("in_proj_weight", pf.uniform({3 * w, w}, std::sqrt(6.0 / (4.0 * w))));
  in_proj_bias = register_parameter("in_proj_bias", pf.zeros({3 * w}));
  out_proj = register_module("out_proj", std::make_shared<nn::Linear>(pf, w, w));
}

torch::Tensor PoolingAttention::forward(const torch::Tensor& query, const torch::Tensor& x) const {
  std::vector<torch::Tensor> w = in_proj_weight.chunk(3, 0);
  std::vector<torch::Tensor> b = in_proj_bias.chunk(3, 0);
  torch::Tensor q = split_heads(torch::linear(query, w[0], b[0]), heads);
  torch::Tensor k = split_heads(torch::linear(x, w[1], b[1]), heads);
  torch::Tensor v = split_heads(torch::linear(x, w[2], b[2]), heads);
  return out_proj->forward(merge_heads(nn::attention(q, k, v, {}, head_scale(width, heads))));
}

MapHead::MapHead(nn::ParamFactory& pf, int64_t w, int64_t h, int64_t mlp_dim, const std::string& act, double eps) {
  probe = register_parameter("probe", pf.normal({1, 1, w}, 1.0));
  attention = register_module("attention", std::make_shared<PoolingAttention>(pf, w, h));
  layernorm = register_module("layernorm", std::make_shared<nn::LayerNorm>(pf, w, eps));
  mlp = register_module("mlp", std::make_shared<Mlp>(pf, w, mlp_dim, act));
}

torch::Tensor MapHead::forward(const torch::Tensor& x) const {
  torch::Tensor h = attention->forward(probe.expand({x.size(0), 1, probe.size(2)}), x);
  return h + mlp->forward(layernorm->forward(h));
}

}  // namespace vtla::vit
