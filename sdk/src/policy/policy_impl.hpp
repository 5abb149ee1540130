#pragma once
// Policy's private state (shared by policy.cpp and policy_io.cpp).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "policy/observation_spec.hpp"
#include "vtla/core/module.hpp"
#include "vtla/policy/composition.hpp"
#include "vtla/data/norm_stats.hpp"
#include "vtla/policy/policy.hpp"

namespace vtla {

class PluginRegistry;

struct Policy::Impl {
  Composition composition;
  ConfigNode config;  // checked (defaults filled, presets expanded, init keys stripped)
  detail::ObservationSpec spec;
  std::vector<std::vector<std::string>> forces_keys;  // per encoder: the tactile keys it reads as raw forces
  std::optional<NormStats> stats;
  int64_t head_state_dim = -1;  // the head's `state_dim` key (-1: the head has none)
  bool meta = false;
  // Files the config names (URDF, tokenizer, sensor layouts): dotted key -> absolute path;
  // save() copies them into <dir>/assets/ so a checkpoint directory is self-contained.
  std::vector<std::pair<std::string, std::string>> assets;

  torch::Tensor normalised_state(const Observation& obs, int64_t ee_state) const;
  torch::Tensor head_state(const torch::Tensor& state) const;  // zero-padded to head_state_dim
  // The prepared observation with the normalised state (returned through `state` too).
  detail::PreparedObservation prepared(const Observation& raw, torch::Tensor& state) const;
  // Prepares, encodes and fuses; each stage's time goes to `timings` when given.
  Context context(const Observation& raw, torch::Tensor& state, bool use_cache, std::vector<StageTime>* timings);
  std::vector<std::pair<std::string, Module*>> modules() const;  // state-dict prefix, module
};

// Every `path` parameter of the policy's blocks (by their plugins' schemas, nested blocks too) and
// of policy.observation.tactile, resolved.
std::vector<std::pair<std::string, std::string>> collect_assets(const ConfigNode& config, const PluginRegistry& registry);

}  // namespace vtla
