#include "vtla/core/weight_map.hpp"

#include <algorithm>
#include <map>
#include <utility>

#include "vtla/core/error.hpp"

namespace vtla {
namespace {

std::regex compile(const std::string& pattern, const std::string& what) {
  try {
    return std::regex(pattern, std::regex::ECMAScript);
  } catch (const std::regex_error& e) {
    throw Error("weight map", what + " pattern '" + pattern + "' is not a valid regex: " + e.what());
  }
}

}  // namespace

WeightMap::WeightMap() = default;
WeightMap::~WeightMap() = default;
WeightMap::WeightMap(const WeightMap&) = default;
WeightMap& WeightMap::operator=(const WeightMap&) = default;
WeightMap::WeightMap(WeightMap&&) noexcept = default;
WeightMap& WeightMap::operator=(WeightMap&&) noexcept = default;

WeightMap WeightMap::from_rules(std::vector<std::string> strip_prefix, std::vector<RenameRule> rename,
                                std::vector<std::string> skip, bool require_all) {
  WeightMap m;
  for (const auto& p : strip_prefix) {
    if (p.empty()) throw Error("weight map", "strip_prefix entries must not be empty");
  }
  m.strip_prefix_ = std::move(strip_prefix);
  m.rename_ = std::move(rename);
  m.skip_ = std::move(skip);
  m.require_all_ = require_all;
  for (const auto& r : m.rename_) m.rename_re_.push_back(compile(r.from, "rename 'from'"));
  for (const auto& s : m.skip_) m.skip_re_.push_back(compile(s, "skip"));
  return m;
}

std::optional<std::string> WeightMap::map_name(const std::string& name, bool& changed) const {
  changed = false;
  for (const auto& re : skip_re_) {
    if (std::regex_search(name, re)) return std::nullopt;
  }
  std::string out = name;
  for (const auto& p : strip_prefix_) {
    if (out.compare(0, p.size(), p) == 0) {
      out.erase(0, p.size());
      changed = true;
      break;
    }
  }
  for (size_t i = 0; i < rename_re_.size(); ++i) {
    if (!std::regex_search(out, rename_re_[i])) continue;
    std::string next = std::regex_replace(out, rename_re_[i], rename_[i].to);
    if (next != out) changed = true;
    out = std::move(next);
  }
  if (out.empty()) throw Error("weight map", "tensor '" + name + "' maps to an empty name");
  return out;
}

std::optional<std::string> WeightMap::apply(const std::string& name) const {
  bool changed = false;
  auto out = map_name(name, changed);
  if (out && require_all_ && !changed) {
    throw Error("weight map", "tensor '" + name + "' is not matched by any strip_prefix or rename rule (require_all)");
  }
  return out;
}

TensorMap WeightMap::apply(const TensorMap& tensors) const {
  TensorMap out;
  std::map<std::string, std::string> source_of;  // target -> source name
  std::vector<std::string> unmatched;
  for (const auto& [name, tensor] : tensors) {
    bool changed = false;
    auto target = map_name(name, changed);
    if (!target) continue;
    if (require_all_ && !changed) {
      unmatched.push_back(name);
      continue;
    }
    auto [it, inserted] = source_of.emplace(*target, name);
    if (!inserted) {
      throw Error("weight map", "tensors '" + it->second + "' and '" + name + "' both map to '" + *target + "'");
    }
    out.emplace(*target, tensor);
  }
  if (!unmatched.empty()) {
    std::string list;
    const size_t shown = std::min<size_t>(unmatched.size(), 5);
    for (size_t i = 0; i < shown; ++i) list += (i ? ", '" : "'") + unmatched[i] + "'";
    if (unmatched.size() > shown) list += " and " + std::to_string(unmatched.size() - shown) + " more";
    throw Error("weight map", std::to_string(unmatched.size()) +
                                  " tensor(s) not matched by any strip_prefix or rename rule (require_all): " + list);
  }
  return out;
}

}  // namespace vtla
