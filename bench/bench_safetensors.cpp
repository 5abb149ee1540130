// Loading safetensors weights: mmap + validated header + copy out into owning tensors, with and
// without conversion (F16 -> F32, the "convert to the module's dtype on load" path).
// Twin: bench/reference/safetensors_numpy.py does the same with numpy on the same file.
#include <unistd.h>

#include <cstdlib>
#include <string>

#include <benchmark/benchmark.h>
#include <torch/torch.h>

#include "vtla/core/tensor_io.hpp"

namespace {

// 32 tensors x 2 MiB of F32 (64 MiB) and the same values as F16, written once per process.
std::string fixture(torch::Dtype dtype) {
  const char* dir = std::getenv("VTLA_BENCH_DIR");
  std::string base = dir ? dir : "/tmp";
  std::string path = base + "/vtla_bench_" + (dtype == torch::kFloat32 ? "f32" : "f16") + ".safetensors";
  if (access(path.c_str(), R_OK) != 0) {
    torch::manual_seed(0);
    vtla::TensorMap m;
    for (int i = 0; i < 32; ++i) m["layers." + std::to_string(i) + ".weight"] = torch::randn({512, 1024}).to(dtype);
    vtla::save_tensors(path, m);
  }
  return path;
}

void BM_LoadF32(benchmark::State& state) {
  const std::string path = fixture(torch::kFloat32);
  for (auto _ : state) benchmark::DoNotOptimize(vtla::load_tensors(path));
  state.SetBytesProcessed(state.iterations() * 32LL * 512 * 1024 * 4);
}
BENCHMARK(BM_LoadF32)->Unit(benchmark::kMillisecond);

void BM_LoadF16AsF32(benchmark::State& state) {
  const std::string path = fixture(torch::kFloat16);
  for (auto _ : state) benchmark::DoNotOptimize(vtla::load_tensors(path, torch::kFloat32));
  state.SetBytesProcessed(state.iterations() * 32LL * 512 * 1024 * 2);
}
BENCHMARK(BM_LoadF16AsF32)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
