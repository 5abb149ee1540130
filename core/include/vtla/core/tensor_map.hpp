#pragma once
// vtla::TensorMap: tensors by dotted name ("blocks.0.attn.q.weight") — what state dicts, weight
// maps and safetensors files exchange. Its own header so weight I/O does not need torch/nn.
#include <map>
#include <string>

#include <torch/types.h>

namespace vtla {

using TensorMap = std::map<std::string, torch::Tensor>;

}  // namespace vtla
