// module_output: a TorchScript forward() result -> tokens [B,N,D] (module_output.hpp).
#include "module_output.hpp"

#include "vtla/core/error.hpp"
#include "vtla/core/types.hpp"

namespace vtla::torchscript {

torch::Tensor output_tokens(const c10::IValue& out, const OutputCheck& c) {
  const std::string ctx = "encoder.torchscript: module " + c.module_path;
  const std::string where = "input '" + c.key + "': ";
  const std::string W = std::to_string(c.width);
  const std::string expected = "expected [B, " + W + "], [B, N, " + W + "] or [B, " + W + ", h, w] (output_width " + W + ")";
  if (!out.isTensor())
    throw Error(ctx, where + "forward() returned a " + out.tagKind() + ", not one tensor; " + expected);
  const torch::Tensor y = out.toTensor();
  const std::string got = "got " + shape_string(shape_of(y));
  if (!y.is_floating_point()) throw Error(ctx, where + "forward() returned a non-float tensor " + shape_string(shape_of(y)));
  if (y.dim() < 2 || y.dim() > 4) throw Error(ctx, where + expected + ", " + got);
  if (y.size(0) != c.batch)
    throw Error(ctx, where + "the input batch is " + std::to_string(c.batch) + " but the output is " + shape_string(shape_of(y)));
  const int64_t d = y.dim() == 4 ? y.size(1) : y.size(-1);
  if (d != c.width) throw Error(ctx, where + expected + ", " + got + " (width " + std::to_string(d) + ")");
  if (y.dim() == 2) return y.unsqueeze(1);
  if (y.dim() == 3) return y;
  return y.flatten(2).transpose(1, 2);  // [B,D,h,w] -> [B,h*w,D]
}

}  // namespace vtla::torchscript
