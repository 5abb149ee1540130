#pragma once
// For tests of plugins: a registry holding the build tree's plugins (VTLA_PLUGIN_DIR) and typed
// creation from a YAML block, e.g.
//   auto enc = vtla::test::make<vtla::Encoder>("type: encoder.vit\nflavour: clip\nwidth: 32");
#include <memory>
#include <string>

#include <torch/types.h>

#include "vtla/core/action_head.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/core/fusion.hpp"
#include "vtla/core/registry.hpp"

#include "build_registry.hpp"

namespace vtla::test {

inline BuildOptions cpu_build(uint64_t seed = 0, bool meta = false) {
  BuildOptions b;
  b.tensor_options = torch::TensorOptions().dtype(torch::kFloat32).device(meta ? torch::kMeta : torch::kCPU);
  b.seed = seed;
  return b;
}

template <class T>
std::shared_ptr<T> make(const std::string& yaml, const BuildOptions& build = cpu_build()) {
  ConfigNode block = parse_yaml(yaml, "<test block>");
  if constexpr (std::is_same_v<T, Encoder>) return registry().create_encoder(block, build);
  else if constexpr (std::is_same_v<T, Fusion>) return registry().create_fusion(block, build);
  else if constexpr (std::is_same_v<T, ActionHead>) return registry().create_action_head(block, build);
  else return registry().create_end_effector(block, build);
}

}  // namespace vtla::test
