#include "vtla/nn/layers.hpp"

#include <cmath>

#include <torch/torch.h>

namespace vtla::nn {

torch::Tensor make_weight(ParamFactory& pf, torch::IntArrayRef shape, int64_t fan_in, const Init& init) {
  switch (init.kind) {
    case Init::kNormal: return pf.normal(shape, init.std);
    case Init::kTruncNormal: return pf.trunc_normal(shape, init.std);
    case Init::kZeros: return pf.zeros(shape);
    case Init::kDefault: break;
  }
  return pf.uniform(shape, 1.0 / std::sqrt(static_cast<double>(std::max<int64_t>(fan_in, 1))));
}

namespace {
torch::Tensor default_bias(ParamFactory& pf, int64_t n, int64_t fan_in, const Init& init) {
  if (init.kind == Init::kDefault) return pf.uniform({n}, 1.0 / std::sqrt(static_cast<double>(std::max<int64_t>(fan_in, 1))));
  return pf.zeros({n});
}
}  // namespace

Linear::Linear(ParamFactory& pf, int64_t in, int64_t out, bool has_bias, const Init& init)
    : in_features(in), out_features(out) {
  weight = register_parameter("weight", make_weight(pf, {out, in}, in, init));
  if (has_bias) bias = register_parameter("bias", default_bias(pf, out, in, init));
}

torch::Tensor Linear::forward(const torch::Tensor& x) const { return torch::linear(x, weight, bias); }

LayerNorm::LayerNorm(ParamFactory& pf, int64_t d, double e) : dim(d), eps(e) {
  weight = register_parameter("weight", pf.ones({d}));
  bias = register_parameter("bias", pf.zeros({d}));
}

torch::Tensor LayerNorm::forward(const torch::Tensor& x) const {
  return torch::layer_norm(x, {dim}, weight, bias, eps);
}

RMSNorm::RMSNorm(ParamFactory& pf, int64_t d, double e) : dim(d), eps(e) {
  weight = register_parameter("weight", pf.zeros({d}));
}

torch::Tensor RMSNorm::forward(const torch::Tensor& x) const {
  torch::Tensor xf = x.to(torch::kFloat32);
  torch::Tensor normed = xf * torch::rsqrt(xf.pow(2).mean(-1, /*keepdim=*/true) + eps);
  return (normed * (1.0 + weight.to(torch::kFloat32))).to(x.scalar_type());
}

GroupNorm::GroupNorm(ParamFactory& pf, int64_t g, int64_t c, double e) : groups(g), channels(c), eps(e) {
  weight = register_parameter("weight", pf.ones({c}));
  bias = register_parameter("bias", pf.zeros({c}));
}

torch::Tensor GroupNorm::forward(const torch::Tensor& x) const {
  return torch::group_norm(x, groups, weight, bias, eps);
}

Embedding::Embedding(ParamFactory& pf, int64_t n, int64_t d, const Init& init) : count(n), dim(d) {
  weight = register_parameter("weight", make_weight(pf, {n, d}, d, init));
}

torch::Tensor Embedding::forward(const torch::Tensor& ids) const { return torch::embedding(weight, ids); }

Conv2d::Conv2d(ParamFactory& pf, int64_t in, int64_t out, int64_t k, int64_t s, int64_t p, bool has_bias)
    : in_channels(in), out_channels(out), kernel(k), stride(s), padding(p) {
  weight = register_parameter("weight", make_weight(pf, {out, in, k, k}, in * k * k, {}));
  if (has_bias) bias = register_parameter("bias", default_bias(pf, out, in * k * k, {}));
}

torch::Tensor Conv2d::forward(const torch::Tensor& x) const {
  return torch::conv2d(x, weight, bias, {stride, stride}, {padding, padding});
}

Conv1d::Conv1d(ParamFactory& pf, int64_t in, int64_t out, int64_t k, int64_t s, int64_t p, bool has_bias)
    : in_channels(in), out_channels(out), kernel(k), stride(s), padding(p) {
  weight = register_parameter("weight", make_weight(pf, {out, in, k}, in * k, {}));
  if (has_bias) bias = register_parameter("bias", default_bias(pf, out, in * k, {}));
}

torch::Tensor Conv1d::forward(const torch::Tensor& x) const {
  return torch::conv1d(x, weight, bias, {stride}, {padding});
}

ConvTranspose1d::ConvTranspose1d(ParamFactory& pf, int64_t in, int64_t out, int64_t k, int64_t s, int64_t p,
                                 bool has_bias)
    : in_channels(in), out_channels(out), kernel(k), stride(s), padding(p) {
  // PyTorch's fan_in for a transposed conv weight [in, out, k] is out * k.
  weight = register_parameter("weight", make_weight(pf, {in, out, k}, out * k, {}));
  if (has_bias) bias = register_parameter("bias", default_bias(pf, out, out * k, {}));
}

torch::Tensor ConvTranspose1d::forward(const torch::Tensor& x) const {
  return torch::conv_transpose1d(x, weight, bias, {stride}, {padding});
}

void freeze(torch::nn::Module& module) {
  for (auto& p : module.parameters(/*recurse=*/true)) p.set_requires_grad(false);
}

}  // namespace vtla::nn
