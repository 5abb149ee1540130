#include "vtla/nn/param_factory.hpp"

#include <sys/mman.h>

#include <algorithm>
#include <cstdint>
#include <mutex>

#include <ATen/CPUGeneratorImpl.h>
#include <ATen/Parallel.h>
#include <torch/torch.h>

namespace vtla::nn {

namespace {

// Tensors above kChunk values are filled chunk by chunk, each chunk from a generator of its own
// seeded by one draw of the factory's stream, on the intra-op threads: paper-scale random init
// (3.2B values) took ~50 s on one thread. The values depend on the seed only, not on the thread
// count. Smaller tensors (every tiny-scale one) draw from the factory's stream directly.
constexpr int64_t kChunk = int64_t{1} << 22;

// A float32 CPU tensor for values about to be written. Large ones are advised onto transparent huge
// pages before their first touch: filling 13 GB of paper-scale weights on 4 KiB pages spent half of
// the composition in the kernel's page-fault path, and GEMMs stream these weights with fewer TLB
// misses. The advice is a hint: where THP is off it does nothing.
torch::Tensor empty_values(torch::IntArrayRef shape) {
  torch::Tensor t = torch::empty(shape, torch::kFloat32);
  constexpr uintptr_t kHuge = uintptr_t{2} << 20;
  const auto start = reinterpret_cast<uintptr_t>(t.data_ptr());
  const uintptr_t begin = (start + kHuge - 1) & ~(kHuge - 1), end = (start + t.nbytes()) & ~(kHuge - 1);
  if (t.nbytes() >= 4 * kHuge && end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
  return t;
}

template <class Fill>
void fill_random(torch::Tensor& t, at::Generator& gen, const Fill& fill) {
  const int64_t n = t.numel();
  if (n <= kChunk) {
    fill(t, gen);
    return;
  }
  uint64_t base = 0;
  {
    std::lock_guard<std::mutex> lock(gen.mutex());
    base = at::check_generator<at::CPUGeneratorImpl>(gen)->random64();
  }
  torch::Tensor flat = t.view({-1});
  const int64_t chunks = (n + kChunk - 1) / kChunk;
  at::parallel_for(0, chunks, 1, [&](int64_t begin, int64_t end) {
    for (int64_t c = begin; c < end; ++c) {
      at::Generator g = at::detail::createCPUGenerator(mix_seed(base, static_cast<uint64_t>(c)));
      torch::Tensor part = flat.narrow(0, c * kChunk, std::min(kChunk, n - c * kChunk));
      fill(part, g);
    }
  });
}

}  // namespace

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
  return finish(empty_values(shape).zero_());
}

torch::Tensor ParamFactory::ones(torch::IntArrayRef shape) const { return constant(shape, 1.0); }

torch::Tensor ParamFactory::constant(torch::IntArrayRef shape, double value) const {
  if (meta()) return torch::empty(shape, options());
  return torch::full(shape, value, options());
}

torch::Tensor ParamFactory::normal(torch::IntArrayRef shape, double std) {
  if (meta() || !build_.random_init) return zeros(shape);
  torch::Tensor t = empty_values(shape);
  fill_random(t, gen_, [std](torch::Tensor& x, at::Generator& g) { x.normal_(0.0, std, g); });
  return finish(t);
}

torch::Tensor ParamFactory::trunc_normal(torch::IntArrayRef shape, double std) {
  if (meta() || !build_.random_init) return zeros(shape);
  torch::Tensor t = empty_values(shape);
  fill_random(t, gen_, [std](torch::Tensor& x, at::Generator& g) { x.normal_(0.0, std, g).clamp_(-2.0 * std, 2.0 * std); });
  return finish(t);
}

torch::Tensor ParamFactory::uniform(torch::IntArrayRef shape, double bound) {
  if (meta() || !build_.random_init) return zeros(shape);
  torch::Tensor t = empty_values(shape);
  fill_random(t, gen_, [bound](torch::Tensor& x, at::Generator& g) { x.uniform_(-bound, bound, g); });
  return finish(t);
}

BuildOptions ParamFactory::child_build(uint64_t index) const {
  BuildOptions b = build_;
  b.seed = mix_seed(build_.seed, index);
  return b;
}

}  // namespace vtla::nn
