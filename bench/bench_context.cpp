// Adds what every benchmark must report to Google Benchmark's context: LibTorch threads and the
// BLAS actually loaded and its threading build (OpenBLAS vs the reference BLAS is a 20x difference
// here; the pthread build's pool fights LibTorch's OpenMP pool at more than one thread).
#include <dlfcn.h>

#include <string>

#include <ATen/Parallel.h>
#include <benchmark/benchmark.h>

namespace {
std::string blas_in_use() {
  using ConfigFn = char* (*)();
  using ParallelFn = int (*)();
  auto config = reinterpret_cast<ConfigFn>(dlsym(RTLD_DEFAULT, "openblas_get_config"));
  if (!config) return "not OpenBLAS (reference BLAS or none loaded)";
  std::string s = config();
  // The build decides whether GEMM shares LibTorch's OpenMP threads or runs a pool of its own.
  if (auto parallel = reinterpret_cast<ParallelFn>(dlsym(RTLD_DEFAULT, "openblas_get_parallel"))) {
    const int p = parallel();
    s += p == 2 ? " [openmp]" : p == 1 ? " [pthread]" : " [serial]";
  }
  return s;
}

struct ContextReporter {
  ContextReporter() {
    benchmark::AddCustomContext("torch_intra_op_threads", std::to_string(at::get_num_threads()));
    benchmark::AddCustomContext("blas", blas_in_use());
  }
} reporter;
}  // namespace
