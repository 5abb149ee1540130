#pragma once
// The TorchScript module's output as tokens [B,N,D]:
//   [B,D]       -> one token [B,1,D] (a pooled embedding);
//   [B,N,D]     -> N tokens as they are;
//   [B,D,h,w]   -> h*w tokens of width D (a feature map, row-major over h, w).
// Anything else (a tuple, another rank, a batch or width that disagrees) is a vtla::Error naming the
// module file, the observation key and both shapes.
#include <string>

#include <torch/script.h>

namespace vtla::torchscript {

struct OutputCheck {
  std::string module_path;  // for messages
  std::string key;
  int64_t batch = 0;
  int64_t width = 0;        // output_width
};

torch::Tensor output_tokens(const c10::IValue& out, const OutputCheck& check);

}  // namespace vtla::torchscript
