// Checking a plugin's config block against its declared parameters (VtlaParamSpec). The checker
// returns a copy of the block with defaults filled in; every problem is a vtla::Error that points
// at the offending key or value (file:line:col) and says what would have been accepted.
#include "vtla/core/param_schema.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

#include "config_detail.hpp"
#include "vtla/core/error.hpp"

namespace vtla {

const VtlaParamSpec* ParamSchema::find(const std::string& name) const {
  for (size_t i = 0; i < n_params; ++i)
    if (params[i].name && name == params[i].name) return &params[i];
  return nullptr;
}

std::vector<std::string> ParamSchema::names() const {
  std::vector<std::string> out;
  for (size_t i = 0; i < n_params; ++i) out.emplace_back(params[i].name ? params[i].name : "");
  return out;
}

namespace {

size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<size_t> row(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    size_t diagonal = row[0];
    row[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diagonal = up;
    }
  }
  return row[b.size()];
}

// " (did you mean 'width'?)" when one candidate is close enough to be a likely typo.
std::string suggestion(const std::string& word, const std::vector<std::string>& candidates) {
  const size_t limit = std::max<size_t>(2, word.size() / 3);
  const std::string* best = nullptr;
  size_t best_d = limit + 1;
  for (const auto& c : candidates) {
    const size_t d = edit_distance(word, c);
    if (d < best_d) {
      best = &c;
      best_d = d;
    }
  }
  return best ? " (did you mean '" + *best + "'?)" : "";
}

std::string join(const std::vector<std::string>& items, const char* sep) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::vector<std::string> split_choices(const char* bar_separated) {
  std::vector<std::string> out;
  std::string item;
  for (const char* c = bar_separated ? bar_separated : ""; ; ++c) {
    if (*c == '|' || *c == '\0') {
      out.push_back(item);
      item.clear();
      if (*c == '\0') break;
    } else {
      item += *c;
    }
  }
  return out;
}

std::string number_text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// min/max of a number (or a list element), with NaN always out of range.
void check_range(const ConfigNode& node, double v, const VtlaParamSpec& spec) {
  const bool has_min = spec.flags & VTLA_PARAM_HAS_MIN;
  const bool has_max = spec.flags & VTLA_PARAM_HAS_MAX;
  const bool below = has_min && !(v >= spec.min_value);
  const bool above = has_max && !(v <= spec.max_value);
  if (!below && !above) return;
  std::string rule;
  if (has_min && has_max)
    rule = "in [" + number_text(spec.min_value) + ", " + number_text(spec.max_value) + "]";
  else if (has_min)
    rule = ">= " + number_text(spec.min_value);
  else
    rule = "<= " + number_text(spec.max_value);
  throw Error(detail::where(node) + node.as_string() + " is out of range: must be " + rule);
}

class Checker {
 public:
  Checker(const ParamSchema& schema, const SchemaLookup& lookup) : schema_(schema), lookup_(lookup) {}

  ConfigNode check_block(const ConfigNode& block) const {
    if (!block.is_map() && !block.is_null())
      throw Error(detail::where(block) + "expected a map of parameters for " + schema_.type + ", got " +
                  detail::describe(block));
    ConfigNode out = block.is_map() ? block : ConfigNode::map(block.loc());
    for (const auto& [key, value] : block.items()) {
      if (key == "type") continue;
      const VtlaParamSpec* spec = schema_.find(key);
      if (!spec) unknown_key(block, key);
      if (value.is_null()) continue;  // a null value counts as absent: defaults apply below
      out.at(key) = check_value(value, *spec);
    }
    for (size_t i = 0; i < schema_.n_params; ++i) {
      const VtlaParamSpec& spec = schema_.params[i];
      const ConfigNode* given = out.find(spec.name);
      if (given && !given->is_null()) continue;
      if (spec.flags & VTLA_PARAM_REQUIRED) {
        const std::string loc = block.loc().str();
        throw Error((loc.empty() ? "" : loc + ": ") + schema_.type + ": missing required key '" + spec.name +
                    "' (" + spec.type + (spec.doc && *spec.doc ? std::string(": ") + spec.doc : "") + ")");
      }
      if (!spec.default_yaml) continue;
      const SourceLoc where{"<default of " + schema_.type + "." + spec.name + ">", 0, 0};
      ConfigNode& filled = out.set(spec.name, detail::parse_yaml_value(spec.default_yaml, where), where);
      if (!filled.is_null()) filled = check_value(filled, spec);
    }
    return out;
  }

 private:
  [[noreturn]] void unknown_key(const ConfigNode& block, const std::string& key) const {
    std::vector<std::string> allowed = schema_.names();
    throw Error(block.key_loc(key).str() + ": unknown key '" + key + "' for " + schema_.type +
                suggestion(key, allowed) + "; allowed keys: " + (allowed.empty() ? "(none)" : join(allowed, ", ")));
  }

  ConfigNode check_value(const ConfigNode& v, const VtlaParamSpec& spec) const {
    const std::string type = spec.type ? spec.type : "";
    if (type == "int") {
      check_range(v, static_cast<double>(v.as_int()), spec);
    } else if (type == "float") {
      check_range(v, v.as_float(), spec);
    } else if (type == "bool") {
      v.as_bool();
    } else if (type == "string") {
      v.as_string();
    } else if (type == "path") {
      if (!v.is_scalar() || v.as_string().empty())
        throw Error(detail::where(v) + "expected a path, got " + detail::describe(v));
    } else if (type == "choice") {
      check_choice(v, spec);
    } else if (type == "int_list") {
      v.as_int_list();
      for (const auto& e : v.elements()) check_range(e, static_cast<double>(e.as_int()), spec);
    } else if (type == "float_list") {
      v.as_float_list();
      for (const auto& e : v.elements()) check_range(e, e.as_float(), spec);
    } else if (type == "string_list") {
      v.as_string_list();
    } else if (type == "map") {
      if (!v.is_map()) throw Error(detail::where(v) + "expected a map, got " + detail::describe(v));
    } else if (type == "component") {
      return check_component(v);
    } else if (type == "component_list") {
      if (!v.is_sequence())
        throw Error(detail::where(v) + "expected a list of components, got " + detail::describe(v));
      ConfigNode out = v;
      for (size_t i = 0; i < v.size(); ++i) out[i] = check_component(v[i]);
      return out;
    } else if (type != "any") {
      throw Error(detail::where(v) + "parameter '" + spec.name + "' of " + schema_.type +
                  " declares the unknown type '" + type + "' (a plugin bug)");
    }
    return v;
  }

  void check_choice(const ConfigNode& v, const VtlaParamSpec& spec) const {
    const std::vector<std::string> choices = split_choices(spec.choices);
    const std::string& s = v.as_string();
    if (std::find(choices.begin(), choices.end(), s) != choices.end()) return;
    throw Error(detail::where(v) + "'" + s + "' is not one of: " + join(choices, ", ") + suggestion(s, choices));
  }

  ConfigNode check_component(const ConfigNode& v) const {
    if (!v.is_map())
      throw Error(detail::where(v) + "expected a component (a map with 'type:'), got " + detail::describe(v));
    const ConfigNode* type = v.find("type");
    if (!type) throw Error(detail::where(v) + "component has no 'type:' key");
    const std::string& name = type->as_string();
    if (!lookup_) return v;
    // Located at the type value, named after the component's key. A lookup may throw its own,
    // richer error (the registry lists the known types); it gets the same location.
    const std::string at = type->loc().str();
    const std::string prefix = (at.empty() ? "" : at + ": ") + (v.key().empty() ? "" : "key '" + v.key() + "': ");
    std::optional<ParamSchema> nested;
    try {
      nested = lookup_(name);
    } catch (const Error& e) {
      throw Error(prefix + e.what());
    }
    if (!nested) throw Error(prefix + "unknown component type '" + name + "'");
    ConfigNode out = Checker(*nested, lookup_).check_block(v);
    ConfigNodeBuilder::relabel(out, v.key());
    return out;
  }

  const ParamSchema& schema_;
  const SchemaLookup& lookup_;

 public:
  // A declared default, checked like a given value (without nested component lookups).
  void check_default(const ConfigNode& value, const VtlaParamSpec& spec) const { check_value(value, spec); }
};

}  // namespace

ConfigNode check_params(const ConfigNode& block, const ParamSchema& schema, const SchemaLookup& lookup) {
  return Checker(schema, lookup).check_block(block);
}

void check_schema(const ParamSchema& schema) {
  static const std::vector<std::string> kTypes = {"int",         "float",       "bool", "string",    "path",
                                                  "choice",      "int_list",    "float_list", "string_list",
                                                  "map",         "component",   "component_list", "any"};
  const SchemaLookup no_lookup;
  const Checker checker(schema, no_lookup);
  std::vector<std::string> seen;
  for (size_t i = 0; i < schema.n_params; ++i) {
    const VtlaParamSpec& spec = schema.params[i];
    const std::string at = schema.type + ": parameter #" + std::to_string(i);
    const std::string name = spec.name ? spec.name : "";
    const bool name_ok = !name.empty() && name.size() <= 128 &&
                         std::all_of(name.begin(), name.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
    if (!name_ok) throw Error(at, "name " + (spec.name ? detail::double_quoted(name) : std::string("(null)")) +
                                      " is not a parameter name (letters, digits and '_', at most 128)");
    const std::string param = schema.type + ": parameter '" + name + "'";
    if (name == "type") throw Error(param, "'type' is reserved: it names the plugin type in every block");
    if (std::find(seen.begin(), seen.end(), name) != seen.end()) throw Error(param, "declared twice");
    seen.push_back(name);
    const std::string type = spec.type ? spec.type : "";
    if (std::find(kTypes.begin(), kTypes.end(), type) == kTypes.end())
      throw Error(param, "unknown type " + detail::double_quoted(type) + " (expected one of " + join(kTypes, ", ") + ")");
    if (type == "choice" && (!spec.choices || !*spec.choices)) throw Error(param, "a choice with no choices");
    const bool has_min = spec.flags & VTLA_PARAM_HAS_MIN, has_max = spec.flags & VTLA_PARAM_HAS_MAX;
    if ((has_min && std::isnan(spec.min_value)) || (has_max && std::isnan(spec.max_value)) ||
        (has_min && has_max && spec.min_value > spec.max_value))
      throw Error(param, "range [" + number_text(spec.min_value) + ", " + number_text(spec.max_value) + "] is empty");
    if (!spec.default_yaml) continue;
    const std::string def = spec.default_yaml;
    try {
      const ConfigNode value = detail::parse_yaml_value(def, SourceLoc{"<default of " + schema.type + "." + name + ">", 0, 0});
      if (!value.is_null()) checker.check_default(value, spec);
    } catch (const Error& e) {
      throw Error(param + " (" + type + ")", "default " + detail::double_quoted(def) + " does not parse: " + e.what());
    }
  }
}

}  // namespace vtla
