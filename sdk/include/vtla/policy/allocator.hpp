#pragma once
// glibc's malloc hands every block above its mmap threshold (128 KiB at first) straight back to the
// kernel when freed, and trims the heap top above 128 KiB. A training step allocates and frees
// the same activation and gradient buffers (hundreds of KiB to MiB each) every time, so each step
// pays fresh page faults for all of them: measured on `vtla train` (tiny pi0, 1 thread), ~10 % of
// the process's time was in the kernel's page-fault path. Raising both thresholds keeps freed
// tensor memory in the process for reuse (the price: RSS stays at its peak, which a training run
// reaches anyway). LibTorch's CPU allocator is plain posix_memalign, so nothing else does this.
#include "vtla/export.hpp"

namespace vtla {

// Sets glibc's M_MMAP_THRESHOLD to 32 MiB (its maximum) and M_TRIM_THRESHOLD to 1 GiB, once per
// process; the MALLOC_MMAP_THRESHOLD_ / MALLOC_TRIM_THRESHOLD_ environment variables, when set,
// win. Returns false where the C library is not glibc (nothing is changed).
VTLA_API bool reuse_freed_tensor_memory();

}  // namespace vtla
