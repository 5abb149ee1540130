#include "vtla/nn/param_factory.hpp"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/torch.h>

namespace vtla::nn {

uint64_t mix_seed(uint64_t seed, uint64_t stream) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ull * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

ParamFactory::ParamFactory(const BuildOptions& build)
    : build_(build), gen_(at::detail::createCPUGenerator(build.seed)) {}

torch::Tensor ParamFactory::finish(torch::Tensor cpu_values) const {
  return cpu_values.to(options().device(), options().dtype().toScalarType());
}

torch::Tensor ParamFactory::zeros(torch::IntArrayRef shape) const {
  if (meta()) return torch::empty(shape, options());
  return torch::zeros(shape, options());
}

torch::Tensor ParamFactory::ones(torch::IntArrayRef shape) const { return constant(shape, 1.0); }

torch::Tensor ParamFactory::constant(torch::IntArrayRef shape, double value) const {
  if (meta()) return torch::empty(shape, options());
  return torch::full(shape, value, options());
}

torch::Tensor ParamFactory::normal(torch::IntArrayRef shape, double std) {
  if (meta() || !build_.random_init) return zeros(shape);
  torch::Tensor t = torch::empty(shape, torch::kFloat32);
  t.normal_(0.0, std, gen_);
  return finish(t);
}

torch::Tensor ParamFactory::trunc_normal(torch::IntArrayRef shape, double std) {
  if (meta() || !build_.random_init) return zeros(shape);
  torch::Tensor t = torch::empty(shape, torch::kFloat32);
  t.normal_(0.0, std, gen_);
  return finish(t.clamp_(-2.0 * std, 2.0 * std));
}

torch::Tensor ParamFactory::uniform(torch::IntArrayRef shape, double bound) {
  if (meta() || !build_.random_init) return zeros(shape);
  torch::Tensor t = torch::empty(shape, torch::kFloat32);
  t.uniform_(-bound, bound, gen_);
  return finish(t);
}

BuildOptions ParamFactory::child_build(uint64_t index) const {
  BuildOptions b = build_;
  b.seed = mix_seed(build_.seed, index);
  return b;
}

}  // namespace vtla::nn
