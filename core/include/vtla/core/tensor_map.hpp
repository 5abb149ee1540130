#pragma once
// vtla::TensorMap: tensors by dotted name ("blocks.0.attn.q.weight") — what state dicts, weight
// maps and safetensors files exchange. The same alias is declared in module.hpp (a repeated alias
// of the same type is legal C++); this header exists so weight I/O does not need torch/nn.
#include <map>
#include <string>

#include <torch/types.h>

namespace vtla {

using TensorMap = std::map<std::string, torch::Tensor>;

}  // namespace vtla
