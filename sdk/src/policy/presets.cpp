// `preset:` expansion (scale files define named blocks; variants name them).
#include <set>

#include "vtla/policy/composition.hpp"
#include "vtla/core/error.hpp"

namespace vtla {

namespace {

std::string known_names(const ConfigNode& presets) {
  std::string out;
  for (const auto& [k, v] : presets.items()) out += (out.empty() ? "" : ", ") + k;
  return out.empty() ? "(none: the config has no presets map)" : out;
}

ConfigNode expand(const ConfigNode& node, const ConfigNode& presets, std::vector<std::string>& stack) {
  if (node.is_sequence()) {
    ConfigNode out = node;
    for (size_t i = 0; i < out.size(); ++i) out[i] = expand(node[i], presets, stack);
    return out;
  }
  if (!node.is_map()) return node;
  ConfigNode out = ConfigNode::map(node.loc());
  if (const ConfigNode* name = node.find("preset")) {
    const std::string& n = name->as_string();
    const ConfigNode* preset = presets.find(n);
    if (!preset)
      throw Error(name->loc().str() + ": unknown preset '" + n + "'; known presets: " + known_names(presets));
    for (const auto& s : stack)
      if (s == n) throw Error(name->loc().str() + ": preset cycle through '" + n + "'");
    if (!preset->is_map()) throw Error(preset->loc().str() + ": preset '" + n + "' must be a map");
    stack.push_back(n);
    out = expand(*preset, presets, stack);
    stack.pop_back();
  }
  ConfigNode own = ConfigNode::map(node.loc());
  for (const auto& [k, v] : node.items())
    if (k != "preset") own.set(k, expand(v, presets, stack), node.key_loc(k));
  return merge(out, own);
}

}  // namespace

ConfigNode expand_presets(const ConfigNode& config) {
  if (!config.is_map()) return config;
  const ConfigNode* presets = config.find("presets");
  ConfigNode empty = ConfigNode::map();
  ConfigNode out = config;
  out.erase("presets");
  for (const char* block : {"policy", "train", "pretrain"})  // composition, training recipe, representation learning
    if (const ConfigNode* b = config.find(block)) {
      std::vector<std::string> stack;
      out.set(block, expand(*b, presets ? *presets : empty, stack), config.key_loc(block));
    }
  return out;
}

}  // namespace vtla
