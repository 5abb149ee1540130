// The YAML adapter of WeightMap (kept apart from weight_map.cpp so the rule engine has no
// dependency on the config tree). Locations in errors come from ConfigNode provenance.
#include <string>
#include <vector>

#include "vtla/core/config.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/weight_map.hpp"

namespace vtla {
namespace {

// A string, or a list of strings.
std::vector<std::string> string_or_list(const ConfigNode& node, const std::string& key) {
  if (node.is_scalar()) return {node.as_string()};
  if (node.is_sequence()) return node.as_string_list();
  if (node.is_null()) return {};
  throw Error(node.loc().str(), "weight map key '" + key + "' must be a string or a list of strings");
}

}  // namespace

WeightMap WeightMap::from_yaml(const ConfigNode& node) {
  if (!node.is_map()) throw Error(node.loc().str(), "a weight map must be a YAML map");
  static const char* const kKeys[] = {"description", "strip_prefix", "rename", "skip", "require_all"};
  for (const auto& key : node.keys()) {
    bool known = false;
    for (const char* k : kKeys) known = known || key == k;
    if (!known) {
      throw Error(node.key_loc(key).str(), "unknown weight map key '" + key +
                                               "' (allowed: description, strip_prefix, rename, skip, require_all)");
    }
  }

  std::vector<std::string> strip;
  std::vector<RenameRule> rename;
  std::vector<std::string> skip;
  bool require_all = false;
  if (const ConfigNode* n = node.find("strip_prefix")) strip = string_or_list(*n, "strip_prefix");
  if (const ConfigNode* n = node.find("skip")) skip = string_or_list(*n, "skip");
  if (const ConfigNode* n = node.find("require_all")) require_all = n->as_bool();
  if (const ConfigNode* n = node.find("rename")) {
    if (!n->is_sequence() && !n->is_null()) {
      throw Error(n->loc().str(), "weight map key 'rename' must be a list of {from: <regex>, to: <replacement>}");
    }
    for (const ConfigNode& r : n->elements()) {
      if (!r.is_map() || !r.has("from") || !r.has("to") || r.size() != 2) {
        throw Error(r.loc().str(), "a rename rule must be a map with exactly the keys 'from' and 'to'");
      }
      rename.push_back({r.at("from").as_string(), r.at("to").as_string()});
    }
  }
  try {
    return from_rules(std::move(strip), std::move(rename), std::move(skip), require_all);
  } catch (const Error& e) {
    throw e.with_context(node.loc().str());
  }
}

WeightMap WeightMap::from_yaml_file(const std::string& path) { return from_yaml(parse_yaml_file(path)); }

}  // namespace vtla
