#pragma once
// safetensors <-> torch::Tensor. load_tensors() copies every tensor out of the mapping (the
// returned tensors own their memory and outlive the file) and can convert floating-point tensors
// to the module's dtype on load; save_tensors() writes contiguous CPU copies atomically.
// Byte-level details and validation live in safetensors.hpp; docs/weights.md has the rules.
#include <map>
#include <optional>
#include <string>

#include <torch/types.h>

#include "vtla/core/export.hpp"
#include "vtla/core/tensor_map.hpp"

namespace vtla {

// Loads every tensor of a safetensors file. F32/F16/BF16/F64 map to kFloat/kHalf/kBFloat16/
// kDouble, I64/I32/I8/U8 to kLong/kInt/kChar/kByte, BOOL to kBool (any non-zero byte is true).
// With `to` (a floating dtype), floating-point tensors are converted to it (round to nearest
// even when narrowing); integer and bool tensors keep their dtype, as Module::to(dtype) does.
// Errors (vtla::Error) name the file and the tensor.
VTLA_CORE_API TensorMap load_tensors(const std::string& path, std::optional<torch::Dtype> to = std::nullopt);

// Writes `tensors` (any device, any layout of strides; detached contiguous CPU copies are taken)
// sorted by name. Supported dtypes: the nine above; anything else (complex, int16, quantized,
// sparse, undefined tensors) is an Error naming the tensor, raised before the file is touched.
VTLA_CORE_API void save_tensors(const std::string& path, const TensorMap& tensors,
                                const std::map<std::string, std::string>& metadata = {});

// The "__metadata__" map of a safetensors file (empty when it has none). Validates the file.
VTLA_CORE_API std::map<std::string, std::string> read_metadata(const std::string& path);

}  // namespace vtla
