#pragma once
// vtla::Module: the base of every neural plugin object. It is a torch::nn::Module (so
// parameters, buffers, submodules and train()/eval() are LibTorch's) plus what the SDK needs on
// top: flat state dicts, strict loading with shape errors that name the key, dtype conversion
// to the module's dtype on load, and parameter counting that works on the `meta` device.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <torch/nn/module.h>
#include <torch/types.h>

#include "vtla/core/build_options.hpp"
#include "vtla/core/export.hpp"
#include "vtla/core/tensor_map.hpp"

namespace vtla {

struct VTLA_CORE_API LoadReport {
  std::vector<std::string> loaded;
  std::vector<std::string> missing;     // in the module, not in the source
  std::vector<std::string> unexpected;  // in the source, not in the module
};

class VTLA_CORE_API Module : public torch::nn::Module {
 public:
  explicit Module(std::string name = "Module");
  ~Module() override;

  // Parameters and buffers under their dotted names ("blocks.0.attn.qkv.weight").
  TensorMap state_dict() const;
  // Copies tensors in (no autograd), converting dtype to each parameter's dtype. A shape mismatch
  // is an Error naming the key and both shapes. With strict, missing or unexpected keys are an
  // Error listing them (first few); without, they are reported.
  LoadReport load_state_dict(const TensorMap& tensors, bool strict = true);

  int64_t parameter_count(bool trainable_only = false) const;  // works on meta tensors
  // train()/eval()/is_training() are torch::nn::Module's.
};

}  // namespace vtla
