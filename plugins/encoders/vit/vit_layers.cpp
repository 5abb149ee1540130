#include "vit_layers.hpp"

#include <cmath>

#include <torch/torch.h>

#include "vtla/nn/attention.hpp"

namespace vtla::vit {

namespace {
double head_scale(int64_t width, int64_t heads) { return 1.0 / std::sqrt(static_cast<double>(width / heads)); }
}  // namespace

PoolingAttention::PoolingAttention(nn::ParamFactory& pf, int64_t w, int64_t h) : width(w), heads(h) {
  // nn.MultiheadAttention: xavier_uniform in_proj, zero biases.
  in_proj_weight = register_parameter("in_proj_weight", pf.uniform({3 * w, w}, std::sqrt(6.0 / (4.0 * w))));
  in_proj_bias = register_parameter("in_proj_bias", pf.zeros({3 * w}));
  out_proj = register_module("out_proj", std::make_shared<nn::Linear>(pf, w, w));
}

torch::Tensor PoolingAttention::forward(const torch::Tensor& query, const torch::Tensor& x) const {
  std::vector<torch::Tensor> w = in_proj_weight.chunk(3, 0);
  std::vector<torch::Tensor> b = in_proj_bias.chunk(3, 0);
  torch::Tensor q = nn::split_heads(torch::linear(query, w[0], b[0]), heads);
  torch::Tensor k = nn::split_heads(torch::linear(x, w[1], b[1]), heads);
  torch::Tensor v = nn::split_heads(torch::linear(x, w[2], b[2]), heads);
  return out_proj->forward(nn::merge_heads(nn::attention(q, k, v, {}, head_scale(width, heads))));
}

MapHead::MapHead(nn::ParamFactory& pf, int64_t w, int64_t h, int64_t mlp_dim, const std::string& act, double eps) {
  probe = register_parameter("probe", pf.normal({1, 1, w}, 1.0));
  attention = register_module("attention", std::make_shared<PoolingAttention>(pf, w, h));
  layernorm = register_module("layernorm", std::make_shared<nn::LayerNorm>(pf, w, eps));
  mlp = register_module("mlp", std::make_shared<nn::Mlp>(pf, w, mlp_dim, act));
}

torch::Tensor MapHead::forward(const torch::Tensor& x) const {
  torch::Tensor h = attention->forward(probe.expand({x.size(0), 1, probe.size(2)}), x);
  return h + mlp->forward(layernorm->forward(h));
}

}  // namespace vtla::vit
