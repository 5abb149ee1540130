#pragma once
// Layers built on ParamFactory, so they work on the meta device. Each is a torch::nn::Module with
// parameters named as PyTorch names them (`weight`, `bias`), so state dicts line up with PyTorch
// twins and public checkpoints. Hold them as std::shared_ptr and register_module() them.
#include <cstdint>
#include <memory>

#include <torch/nn/module.h>
#include <torch/types.h>

#include "vtla/nn/param_factory.hpp"

namespace vtla::nn {

// How a weight starts: PyTorch's default for the layer (uniform +-1/sqrt(fan_in)), or normal/
// truncated normal with a std, or zeros.
struct Init {
  enum Kind { kDefault, kNormal, kTruncNormal, kZeros } kind = kDefault;
  double std = 0.02;
  static Init normal(double std) { return {kNormal, std}; }
  static Init trunc_normal(double std) { return {kTruncNormal, std}; }
  static Init zeros() { return {kZeros, 0.0}; }
};

// Fills `shape` per `init` (fan_in for the default bound).
torch::Tensor make_weight(ParamFactory& pf, torch::IntArrayRef shape, int64_t fan_in, const Init& init);

class Linear : public torch::nn::Module {
 public:
  Linear(ParamFactory& pf, int64_t in, int64_t out, bool bias = true, const Init& init = {});
  torch::Tensor forward(const torch::Tensor& x) const;
  int64_t in_features, out_features;
  torch::Tensor weight;  // [out, in]
  torch::Tensor bias;    // [out] or undefined
};

class LayerNorm : public torch::nn::Module {
 public:
  LayerNorm(ParamFactory& pf, int64_t dim, double eps = 1e-5);
  torch::Tensor forward(const torch::Tensor& x) const;
  int64_t dim;
  double eps;
  torch::Tensor weight, bias;
};

// Gemma's RMSNorm: x * rsqrt(mean(x^2) + eps) * (1 + w), computed in float32; w starts at zero
// (checkpoints store w of (1 + w)).
class RMSNorm : public torch::nn::Module {
 public:
  RMSNorm(ParamFactory& pf, int64_t dim, double eps = 1e-6);
  torch::Tensor forward(const torch::Tensor& x) const;
  int64_t dim;
  double eps;
  torch::Tensor weight;
};

class GroupNorm : public torch::nn::Module {
 public:
  GroupNorm(ParamFactory& pf, int64_t groups, int64_t channels, double eps = 1e-5);
  torch::Tensor forward(const torch::Tensor& x) const;
  int64_t groups, channels;
  double eps;
  torch::Tensor weight, bias;
};

class Embedding : public torch::nn::Module {
 public:
  Embedding(ParamFactory& pf, int64_t count, int64_t dim, const Init& init = Init::normal(1.0));
  torch::Tensor forward(const torch::Tensor& ids) const;  // not on meta (index_select)
  int64_t count, dim;
  torch::Tensor weight;  // [count, dim]
};

class Conv2d : public torch::nn::Module {
 public:
  Conv2d(ParamFactory& pf, int64_t in, int64_t out, int64_t kernel, int64_t stride = 1, int64_t padding = 0,
         bool bias = true);
  torch::Tensor forward(const torch::Tensor& x) const;
  int64_t in_channels, out_channels, kernel, stride, padding;
  torch::Tensor weight, bias;  // [out, in, k, k]
};

class Conv1d : public torch::nn::Module {
 public:
  Conv1d(ParamFactory& pf, int64_t in, int64_t out, int64_t kernel, int64_t stride = 1, int64_t padding = 0,
         bool bias = true);
  torch::Tensor forward(const torch::Tensor& x) const;
  int64_t in_channels, out_channels, kernel, stride, padding;
  torch::Tensor weight, bias;  // [out, in, k]
};

class ConvTranspose1d : public torch::nn::Module {
 public:
  ConvTranspose1d(ParamFactory& pf, int64_t in, int64_t out, int64_t kernel, int64_t stride = 1,
                  int64_t padding = 0, bool bias = true);
  torch::Tensor forward(const torch::Tensor& x) const;
  int64_t in_channels, out_channels, kernel, stride, padding;
  torch::Tensor weight, bias;  // [in, out, k]
};

// Stops gradients for every parameter of `module` (the `freeze:` option of encoders).
void freeze(torch::nn::Module& module);

}  // namespace vtla::nn
