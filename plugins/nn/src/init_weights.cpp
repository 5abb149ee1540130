#include "vtla/nn/init_weights.hpp"

#include "vtla/core/config_dirs.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/tensor_io.hpp"

namespace vtla::nn {

void apply_init(Module& module, const ConfigNode& init, const BuildOptions& build, const Rename& rename) {
  if (init.as_string() == "scratch" || build.tensor_options.device().is_meta()) return;
  const std::string path = resolve_config_path(init, default_config_dirs());
  try {
    TensorMap tensors = load_tensors(path, build.tensor_options.dtype().toScalarType());
    if (rename) tensors = rename(tensors);
    module.load_state_dict(tensors, /*strict=*/true);
  } catch (const Error& e) {
    throw e.with_context("init: " + path + " (" + init.loc().str() + ")");
  }
}

}  // namespace vtla::nn
