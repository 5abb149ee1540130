#pragma once
// Parameter creation for plugin modules. LibTorch's stock layers allocate on CPU in their
// constructors, and Module::to(kMeta) throws in LibTorch 1.13, so every parameter is created
// here directly with the build's TensorOptions: on `meta` nothing is allocated (paper-scale
// counting), otherwise values are drawn on CPU from a generator seeded by BuildOptions::seed and
// moved to the target device/dtype. Without random_init the tensors are zeros (weights follow).
#include <cstdint>
#include <vector>

#include <ATen/core/Generator.h>
#include <torch/types.h>

#include "vtla/core/build_options.hpp"

namespace vtla::nn {

class ParamFactory {
 public:
  explicit ParamFactory(const BuildOptions& build);

  const BuildOptions& build() const { return build_; }
  const torch::TensorOptions& options() const { return build_.tensor_options; }
  bool meta() const { return build_.tensor_options.device().is_meta(); }

  torch::Tensor zeros(torch::IntArrayRef shape) const;
  torch::Tensor ones(torch::IntArrayRef shape) const;
  torch::Tensor constant(torch::IntArrayRef shape, double value) const;
  torch::Tensor normal(torch::IntArrayRef shape, double std);
  torch::Tensor trunc_normal(torch::IntArrayRef shape, double std);  // clipped at +-2 std
  torch::Tensor uniform(torch::IntArrayRef shape, double bound);      // U(-bound, bound)

  // BuildOptions for a child object (encoder.dual's children ...) with a seed of its own, so two
  // identical children do not start from identical weights.
  BuildOptions child_build(uint64_t index) const;

 private:
  torch::Tensor finish(torch::Tensor cpu_values) const;
  BuildOptions build_;
  at::Generator gen_;
};

// Mixes a seed with a stream index (splitmix64), for child seeds and per-block seeds.
uint64_t mix_seed(uint64_t seed, uint64_t stream);

}  // namespace vtla::nn
