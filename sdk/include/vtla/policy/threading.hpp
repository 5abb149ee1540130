#pragma once
// Threads for everything the SDK computes, set from one place. LibTorch runs element-wise and
// reduction kernels on its intra-op pool (libgomp); OpenBLAS runs GEMM. With the OpenMP build of
// OpenBLAS (what scripts/setup selects) both run on the same libgomp threads, so one call sets both.
// With the pthread build, OpenBLAS keeps a second pool whose threads spin against LibTorch's on
// the same cores; set_threads() still sets both counts, and threading_info() reports the build so
// benchmarks and `--threads` users can see which one they run.
#include <string>

#include "vtla/export.hpp"

namespace vtla {

struct VTLA_API ThreadingInfo {
  int intra_op = 1;          // LibTorch intra-op threads
  int blas = 0;              // OpenBLAS threads (0: OpenBLAS not loaded)
  std::string blas_runtime;  // "openmp" | "pthread" | "serial" | "none"
  std::string blas_config;   // openblas_get_config(): version, core, MAX_THREADS
  std::string summary() const;  // "torch 2 threads, OpenBLAS 0.3.21 (openmp) 2 threads"
};

// Sets LibTorch's intra-op threads and OpenBLAS's threads to n (n >= 1). The first call with n > 1
// under a pthread OpenBLAS prints one warning naming the fix.
VTLA_API void set_threads(int n);
VTLA_API ThreadingInfo threading_info();

}  // namespace vtla
