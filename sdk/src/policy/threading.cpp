#include "vtla/policy/threading.hpp"

#include <dlfcn.h>

#include <atomic>
#include <iostream>

#include <ATen/Parallel.h>

#include "vtla/core/error.hpp"

namespace vtla {

namespace {

// OpenBLAS is reached through dlsym: the SDK links LibTorch, which links whichever libblas.so.3
// the system's alternatives select; nothing here may assume it is OpenBLAS.
template <class Fn>
Fn openblas(const char* name) {
  return reinterpret_cast<Fn>(dlsym(RTLD_DEFAULT, name));
}

std::string blas_runtime_name() {
  auto parallel = openblas<int (*)()>("openblas_get_parallel");
  if (!parallel) return "none";
  switch (parallel()) {
    case 0: return "serial";
    case 1: return "pthread";
    case 2: return "openmp";
    default: return "unknown";
  }
}

}  // namespace

std::string ThreadingInfo::summary() const {
  std::string s = "torch " + std::to_string(intra_op) + " thread" + (intra_op == 1 ? "" : "s") + ", ";
  if (blas_runtime == "none") return s + "BLAS not OpenBLAS";
  std::string version = blas_config.substr(0, blas_config.find(' ', blas_config.find(' ') + 1));
  return s + version + " (" + blas_runtime + ") " + std::to_string(blas) + " thread" + (blas == 1 ? "" : "s");
}

void set_threads(int n) {
  if (n < 1) throw Error("threads", "must be >= 1, got " + std::to_string(n));
  at::set_num_threads(n);  // omp_set_num_threads too: an OpenMP OpenBLAS follows it
  if (auto set = openblas<void (*)(int)>("openblas_set_num_threads")) set(n);
  static std::atomic<bool> warned{false};
  if (n > 1 && blas_runtime_name() == "pthread" && !warned.exchange(true))
    std::cerr << "warning: OpenBLAS is the pthread build: its thread pool competes with LibTorch's OpenMP pool, "
                 "so more than 1 thread runs slower. Select the OpenMP build (scripts/setup does: "
                 "update-alternatives --set libblas.so.3-x86_64-linux-gnu .../openblas-openmp/libblas.so.3, "
                 "the same for liblapack.so.3 and libopenblas.so.0).\n";
}

ThreadingInfo threading_info() {
  ThreadingInfo info;
  info.intra_op = at::get_num_threads();
  info.blas_runtime = blas_runtime_name();
  if (auto threads = openblas<int (*)()>("openblas_get_num_threads")) info.blas = threads();
  if (auto config = openblas<char* (*)()>("openblas_get_config")) info.blas_config = config();
  return info;
}

}  // namespace vtla
