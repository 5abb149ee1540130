#pragma once
// The `init:` key of neural plugins: "scratch" keeps the seeded initialisation; any other value is
// a path (resolved like every config path: next to the config file, then the config dirs) to a
// safetensors file loaded strictly into the module, optionally renamed first (torchvision names ->
// the plugin's). On the meta device nothing is read, so paper-scale counting needs no files.
#include <functional>

#include "vtla/core/build_options.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/module.hpp"
#include "vtla/core/tensor_map.hpp"

namespace vtla::nn {

using Rename = std::function<TensorMap(const TensorMap&)>;

void apply_init(Module& module, const ConfigNode& init, const BuildOptions& build, const Rename& rename = {});

}  // namespace vtla::nn
