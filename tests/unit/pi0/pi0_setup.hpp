#pragma once
// Shared tiny pi0 setup for the unit tests: a backbone (width 32) and an expert (width 24) with
// depth 2, 2 heads, 1 KV head, head_dim 8, and a two-group prefix with invalid tokens and an ar mark.
#include <memory>
#include <string>
#include <vector>

#include <ATen/CPUGeneratorImpl.h>
#include <torch/types.h>

#include "flow_matching_head.hpp"
#include "plugin_fixture.hpp"
#include "vtla/core/param_schema.hpp"

namespace pi0test {

inline const char* kFusionYaml =
    "type: fusion.prefix_transformer\nwidth: 32\ndepth: 2\nmlp_dim: 48\nheads: 2\nkv_heads: 1\nhead_dim: 8\n";
inline const char* kHeadYaml =
    "type: action_head.flow_matching\nhorizon: 4\naction_dim: 3\nstate_dim: 5\nwidth: 24\ndepth: 2\n"
    "mlp_dim: 40\nheads: 2\nkv_heads: 1\nhead_dim: 8\n";

// The tiny block with overrides ("depth=3").
inline vtla::ConfigNode block(const char* yaml, const std::vector<std::string>& overrides) {
  vtla::ConfigNode b = vtla::parse_yaml(yaml, "<test block>");
  for (const auto& o : overrides) vtla::apply_override(b, o);
  return b;
}

inline std::shared_ptr<vtla::Fusion> make_fusion(const std::vector<std::string>& overrides = {}, uint64_t seed = 0,
                                                 bool meta = false) {
  return vtla::test::registry().create_fusion(block(kFusionYaml, overrides), vtla::test::cpu_build(seed, meta));
}

// The head class itself (not through the plugin), config checked against the plugin's schema.
inline std::shared_ptr<vtla::heads::FlowMatchingHead> make_head(const std::vector<std::string>& overrides = {},
                                                                uint64_t seed = 1, bool meta = false) {
  auto schema = vtla::test::registry().schema_of(vtla::heads::FlowMatchingHead::kType);
  vtla::ConfigNode cfg = vtla::check_params(block(kHeadYaml, overrides), *schema);
  vtla::PluginArgs args{cfg, vtla::test::cpu_build(seed, meta), nullptr, vtla::heads::FlowMatchingHead::kType};
  return std::make_shared<vtla::heads::FlowMatchingHead>(args);
}

// Two groups, B = 2: "images" 5 tokens (element 1 has two invalid), "prompt" 4 tokens with ar
// [0, 0, 1, 0] (element 0's last token invalid).
inline std::vector<vtla::Tokens> prefix_groups(int64_t width = 32, uint64_t seed = 7) {
  auto gen = at::detail::createCPUGenerator(seed);
  vtla::Tokens img{torch::randn({2, 5, width}, gen), torch::ones({2, 5}, torch::kBool),
                   torch::zeros({5}, torch::kLong), "images/base"};
  img.valid[1][2] = false;
  img.valid[1][4] = false;
  vtla::Tokens txt{torch::randn({2, 4, width}, gen), torch::ones({2, 4}, torch::kBool),
                   torch::tensor({0, 0, 1, 0}, torch::kLong), "prompt"};
  txt.valid[0][3] = false;
  return {img, txt};
}

inline double max_abs(const torch::Tensor& a, const torch::Tensor& b) { return (a - b).abs().max().item<double>(); }

}  // namespace pi0test
