// YAML text <-> ConfigNode. Parsing goes through yaml-cpp and records, for every value and map
// key, where it was written (yaml-cpp marks are 0-based; SourceLoc is 1-based). Emission is our
// own: block style, insertion order, and quotes exactly where a plain scalar would read back as a
// different type, so parse_yaml(to_yaml(x)) == x.
#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "config_detail.hpp"
#include "vtla/core/bounded_read.hpp"
#include "vtla/core/error.hpp"
#include "yaml_limits.hpp"

namespace vtla {
namespace {

SourceLoc loc_of(const YAML::Mark& mark, const std::string& name) {
  SourceLoc loc;
  loc.file = name;
  if (mark.line >= 0) loc.line = mark.line + 1;
  if (mark.column >= 0) loc.column = mark.column + 1;
  return loc;
}

SourceLoc loc_of(const detail::YamlLimitExceeded& e, const std::string& name) {
  YAML::Mark mark;
  mark.line = e.line;
  mark.column = e.column;
  return loc_of(mark, name);
}

// A structural problem found while converting yaml-cpp's tree (bad or duplicate key). The callers
// word it: parse_yaml as "file:line:col: ...", parse_yaml_value relative to its own location.
struct BuildError {
  SourceLoc at;
  std::string what;
};

const char* kind_word(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Null: return "null";
    default: return "a scalar";
  }
}

// Limits on one document (yaml_limits.hpp): aliases share nodes in yaml-cpp's tree but are copied
// into a ConfigNode, so a 9-level alias bomb of a few hundred bytes would expand to 10^9 values
// here. check_yaml_limits refuses such a document before yaml-cpp builds its tree; the budget
// below is the same limit kept where the copies are made.
constexpr size_t kMaxValues = detail::kMaxYamlValues;
constexpr size_t kMaxDepth = detail::kMaxYamlDepth;

struct Budget {
  size_t values = 0;
  size_t depth = 0;
};

ConfigNode build(const YAML::Node& n, const std::string& name, Budget& budget) {
  const SourceLoc loc = loc_of(n.Mark(), name);
  if (++budget.values > kMaxValues)
    throw BuildError{loc, "refused: the document expands to more than " + std::to_string(kMaxValues) +
                              " values, the limit for one config (aliases count as copies: a YAML alias bomb?)"};
  struct Nest {
    Budget& b;
    explicit Nest(Budget& x) : b(x) { ++b.depth; }
    ~Nest() { --b.depth; }
  } nest(budget);
  if (budget.depth > kMaxDepth)
    throw BuildError{loc, "refused: lists and maps nest deeper than " + std::to_string(kMaxDepth) + " levels, the limit for one config"};
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      // yaml-cpp tags plain scalars "?"; quoted, block (| >) and explicitly tagged ones are not plain.
      return ConfigNode::scalar(n.Scalar(), loc, n.Tag() != "?");
    case YAML::NodeType::Sequence: {
      ConfigNode seq = ConfigNode::sequence(loc);
      for (const auto& e : n) seq.push_back(build(e, name, budget));
      return seq;
    }
    case YAML::NodeType::Map: {
      ConfigNode map = ConfigNode::map(loc);
      for (auto it = n.begin(); it != n.end(); ++it) {
        const SourceLoc key_loc = loc_of(it->first.Mark(), name);
        if (!it->first.IsScalar())
          throw BuildError{key_loc, std::string("map keys must be scalars, got ") + kind_word(it->first)};
        const std::string& key = it->first.Scalar();
        if (map.has(key))
          throw BuildError{key_loc, "duplicate key '" + key + "' (first at line " +
                                        std::to_string(map.key_loc(key).line) + ")"};
        ConfigNode value = build(it->second, name, budget);
        // An empty value ("key:" then a newline) is marked at the next token; point at the key.
        if (value.is_null() && value.loc().line != key_loc.line) value.set_loc(key_loc);
        map.set(key, std::move(value), key_loc);
      }
      return map;
    }
    default: return ConfigNode::null(loc);
  }
}

YAML::Node load_yaml(const std::string& text, const std::string& name) {
  try {
    detail::check_yaml_limits(text);
    return YAML::Load(text);
  } catch (const detail::YamlLimitExceeded& e) {
    throw Error(loc_of(e, name).str() + ": " + e.what);
  } catch (const YAML::Exception& e) {
    throw Error(loc_of(e.mark, name).str() + ": malformed YAML: " + e.msg);
  }
}

// ---- Emission ----

std::string scalar_text(const ConfigNode& n) {
  if (detail::value_type(n) == detail::ScalarType::Null) return "null";
  const std::string& s = n.as_string();
  if (!n.quoted()) return detail::plain_safe(s) ? s : detail::double_quoted(s);
  const bool plain_ok = detail::plain_safe(s) && !detail::may_read_as_non_string(s);
  return plain_ok ? s : detail::double_quoted(s);
}

std::string key_text(const std::string& key) {
  const detail::ScalarType t = detail::plain_type(key);
  const bool plain_ok = detail::plain_safe(key) && t != detail::ScalarType::Null && t != detail::ScalarType::Bool;
  return plain_ok ? key : detail::double_quoted(key);
}

bool is_block(const ConfigNode& n) { return (n.is_map() || n.is_sequence()) && n.size() > 0; }

std::string inline_text(const ConfigNode& n) {
  if (n.is_map()) return "{}";
  if (n.is_sequence()) return "[]";
  return scalar_text(n);
}

void emit_block(const ConfigNode& n, size_t indent, std::string& out) {
  const std::string pad(indent, ' ');
  if (n.is_map()) {
    for (const auto& [k, v] : n.items()) {
      out += pad + key_text(k) + ":";
      if (is_block(v)) {
        out += "\n";
        emit_block(v, indent + 2, out);
      } else {
        out += " " + inline_text(v) + "\n";
      }
    }
    return;
  }
  for (const auto& e : n.elements()) {
    if (!is_block(e)) {
      out += pad + "- " + inline_text(e) + "\n";
      continue;
    }
    // Compact form: the element rendered two deeper, its first indent replaced by "- ".
    std::string item;
    emit_block(e, indent + 2, item);
    out += pad + "- " + item.substr(indent + 2);
  }
}

}  // namespace

ConfigNode parse_yaml(const std::string& text, const std::string& name) {
  const YAML::Node root = load_yaml(text, name);
  try {
    Budget budget;
    return build(root, name, budget);
  } catch (const BuildError& e) {
    throw Error(e.at.str() + ": " + e.what);
  } catch (const YAML::Exception& e) {
    throw Error(loc_of(e.mark, name).str() + ": malformed YAML: " + e.msg);
  }
}

ConfigNode parse_yaml_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw Error("config file not found: '" + path + "'");
  if (std::filesystem::is_directory(path, ec)) throw Error("config path is a directory, not a file: '" + path + "'");
  const std::optional<std::string> text = read_file_bounded(path, detail::kMaxYamlFileBytes, path, "one YAML file");
  if (!text) throw Error("cannot read config file '" + path + "'");
  return parse_yaml(*text, path);
}

std::string to_yaml(const ConfigNode& node) {
  if (!is_block(node)) return inline_text(node) + "\n";
  std::string out;
  emit_block(node, 0, out);
  return out;
}

namespace detail {
namespace {
std::string column_note(const SourceLoc& at) {
  return at.column > 0 ? " (column " + std::to_string(at.column) + ")" : "";
}
}  // namespace

ConfigNode parse_yaml_value(const std::string& text, const SourceLoc& loc) {
  ConfigNode value;
  try {
    Budget budget;
    detail::check_yaml_limits(text);
    value = build(YAML::Load(text), loc.file, budget);
  } catch (const detail::YamlLimitExceeded& e) {
    throw Error(loc.str() + ": malformed value '" + text + "': " + e.what + column_note(loc_of(e, "")));
  } catch (const YAML::Exception& e) {
    throw Error(loc.str() + ": malformed value '" + text + "': " + e.msg + column_note(loc_of(e.mark, "")));
  } catch (const BuildError& e) {
    throw Error(loc.str() + ": malformed value '" + text + "': " + e.what + column_note(e.at));
  }
  ConfigNodeBuilder::relocate(value, loc);
  return value;
}

}  // namespace detail
}  // namespace vtla
