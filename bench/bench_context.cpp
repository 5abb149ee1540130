// Adds what every benchmark must report to Google Benchmark's context: LibTorch threads and the
// BLAS actually loaded (OpenBLAS pthread vs the reference BLAS is a 20x difference here).
#include <dlfcn.h>

#include <string>

#include <ATen/Parallel.h>
#include <benchmark/benchmark.h>

namespace {
std::string blas_in_use() {
  using ConfigFn = char* (*)();
  if (auto fn = reinterpret_cast<ConfigFn>(dlsym(RTLD_DEFAULT, "openblas_get_config"))) return fn();
  return "not OpenBLAS (reference BLAS or none loaded)";
}

struct ContextReporter {
  ContextReporter() {
    benchmark::AddCustomContext("torch_intra_op_threads", std::to_string(at::get_num_threads()));
    benchmark::AddCustomContext("blas", blas_in_use());
  }
} reporter;
}  // namespace
