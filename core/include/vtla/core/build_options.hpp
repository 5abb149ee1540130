#pragma once
// How plugin objects allocate. Kept apart from module.hpp so that plugins without tensors (the
// end-effectors) include only c10's light TensorOptions header, not all of LibTorch.
#include <cstdint>

#include <c10/core/TensorOptions.h>

#include "vtla/core/export.hpp"

namespace vtla {

// dtype/device for parameters (kMeta to count without allocating), whether to randomly initialise,
// and the seed for that initialisation.
struct VTLA_CORE_API BuildOptions {
  c10::TensorOptions tensor_options = c10::TensorOptions().dtype(c10::kFloat);
  bool random_init = true;
  uint64_t seed = 0;
};

}  // namespace vtla
