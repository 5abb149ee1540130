#include "vtla/nn/transformer_block.hpp"

#include <cmath>

#include <torch/torch.h>

#include "vtla/nn/activations.hpp"
#include "vtla/nn/attention.hpp"

namespace vtla::nn {

torch::Tensor split_heads(const torch::Tensor& x, int64_t heads) {
  return x.reshape({x.size(0), x.size(1), heads, x.size(2) / heads}).transpose(1, 2);
}

torch::Tensor merge_heads(const torch::Tensor& x) {
  return x.transpose(1, 2).reshape({x.size(0), x.size(2), x.size(1) * x.size(3)});
}

SelfAttention::SelfAttention(ParamFactory& pf, int64_t w, int64_t h) : width(w), heads(h) {
  q = register_module("q", std::make_shared<Linear>(pf, w, w));
  k = register_module("k", std::make_shared<Linear>(pf, w, w));
  v = register_module("v", std::make_shared<Linear>(pf, w, w));
  proj = register_module("proj", std::make_shared<Linear>(pf, w, w));
}

torch::Tensor SelfAttention::forward(const torch::Tensor& x, const torch::Tensor& mask) const {
  const double scale = 1.0 / std::sqrt(static_cast<double>(width / heads));
  torch::Tensor out = attention(split_heads(q->forward(x), heads), split_heads(k->forward(x), heads),
                                split_heads(v->forward(x), heads), mask, scale);
  return proj->forward(merge_heads(out));
}

Mlp::Mlp(ParamFactory& pf, int64_t w, int64_t hidden, std::string act) : activation(std::move(act)) {
  fc1 = register_module("fc1", std::make_shared<Linear>(pf, w, hidden));
  fc2 = register_module("fc2", std::make_shared<Linear>(pf, hidden, w));
}

torch::Tensor Mlp::forward(const torch::Tensor& x) const { return fc2->forward(activate(activation, fc1->forward(x))); }

TransformerBlock::TransformerBlock(ParamFactory& pf, int64_t w, int64_t h, int64_t mlp_dim, const std::string& act,
                                   double eps) {
  norm1 = register_module("norm1", std::make_shared<LayerNorm>(pf, w, eps));
  attn = register_module("attn", std::make_shared<SelfAttention>(pf, w, h));
  norm2 = register_module("norm2", std::make_shared<LayerNorm>(pf, w, eps));
  mlp = register_module("mlp", std::make_shared<Mlp>(pf, w, mlp_dim, act));
}

torch::Tensor TransformerBlock::forward(const torch::Tensor& x, const torch::Tensor& mask) const {
  torch::Tensor h = x + attn->forward(norm1->forward(x), mask);
  return h + mlp->forward(norm2->forward(h));
}

}  // namespace vtla::nn
