#pragma once
// WeightMap: renames the tensors of a foreign checkpoint (HF CLIP/SigLIP, lerobot pi0, ...) into
// this SDK's names by rules, not code, so a new checkpoint layout is a YAML file in
// configs/weight_maps/ rather than a loader. For each source name, in this order:
//   1. skip:         if any pattern matches (std::regex search, ECMAScript) the *source* name,
//                    the tensor is dropped;
//   2. strip_prefix: the first listed prefix the name starts with is removed (at most one);
//   3. rename:       every rule is applied in order to the result, like Python's re.sub: each
//                    non-overlapping match of `from` is replaced by `to` ($1, $2 ... refer to
//                    groups; anchor with ^...$ to match whole names);
//   4. require_all:  if set, a name that no strip_prefix or rename rule changed is an Error (a
//                    checkpoint with names the map does not know fails loudly).
// docs/weights.md shows the YAML form.
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "vtla/core/export.hpp"
#include "vtla/core/tensor_map.hpp"

namespace vtla {

class ConfigNode;

struct VTLA_CORE_API RenameRule {
  std::string from;  // ECMAScript regex
  std::string to;    // replacement; $1.. are groups, $& the match, $$ a dollar
};

class VTLA_CORE_API WeightMap {
 public:
  WeightMap();  // the identity map: every name passes through unchanged
  ~WeightMap();
  WeightMap(const WeightMap&);
  WeightMap& operator=(const WeightMap&);
  WeightMap(WeightMap&&) noexcept;
  WeightMap& operator=(WeightMap&&) noexcept;

  // Builds a map from rules; an invalid regex is an Error naming the pattern.
  static WeightMap from_rules(std::vector<std::string> strip_prefix, std::vector<RenameRule> rename,
                              std::vector<std::string> skip = {}, bool require_all = false);

  // From a YAML map with keys strip_prefix (string or list), rename (list of {from, to}),
  // skip (string or list), require_all (bool) and an optional free-text description.
  // Unknown keys and wrong types are Errors carrying the file:line of the node.
  // (Implemented in weight_map_yaml.cpp, which needs config.cpp.)
  static WeightMap from_yaml(const ConfigNode& node);
  static WeightMap from_yaml_file(const std::string& path);

  // The target name for `name`, or nullopt when a skip rule drops it. With require_all, a name
  // that no rule changes is an Error naming it. An empty result is an Error.
  std::optional<std::string> apply(const std::string& name) const;

  // Maps every tensor (the tensors themselves are shared, not copied). Two source names that map
  // to the same target are an Error naming both; with require_all, every unmatched name is
  // listed (the first few) in one Error.
  TensorMap apply(const TensorMap& tensors) const;

  const std::vector<std::string>& strip_prefixes() const noexcept { return strip_prefix_; }
  const std::vector<RenameRule>& renames() const noexcept { return rename_; }
  const std::vector<std::string>& skips() const noexcept { return skip_; }
  bool require_all() const noexcept { return require_all_; }

 private:
  // Maps one name; `changed` reports whether a strip or rename rule altered it.
  std::optional<std::string> map_name(const std::string& name, bool& changed) const;

  std::vector<std::string> strip_prefix_;
  std::vector<RenameRule> rename_;
  std::vector<std::string> skip_;
  bool require_all_ = false;
  std::vector<std::regex> rename_re_;  // parallel to rename_
  std::vector<std::regex> skip_re_;    // parallel to skip_
};

}  // namespace vtla
