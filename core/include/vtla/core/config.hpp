#pragma once
// Configuration tree with provenance. YAML files are parsed with yaml-cpp into ConfigNode, which
// remembers for every value the file and line it came from (or the `--set` override that set it),
// so that errors after `base:` merging still point at the right file:line.
//
//   ConfigNode cfg = load_config("configs/variants/omnivtla.yaml", {"policy.chunk=16"});
//   int64_t h = cfg.at("policy").at("chunk").as_int();
//
// Merge rules (docs/configs.md): a file may have a top-level `base: <path relative to the file>`
// (or a list of paths, merged left to right); maps deep-merge over the base, scalars and lists replace.
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "vtla/core/export.hpp"

namespace vtla {

// Where a value came from: "configs/scales/tiny.yaml:12:3" or "--set policy.chunk=16".
struct VTLA_CORE_API SourceLoc {
  std::string file;  // file path as given, or "--set ..." for overrides, or "<default>" / "<memory>"
  int line = 0;      // 1-based; 0 when unknown
  int column = 0;    // 1-based; 0 when unknown
  std::string str() const;  // "file:line:col" or "file"
};

class VTLA_CORE_API ConfigNode {
 public:
  enum class Kind { Null, Scalar, Sequence, Map };

  ConfigNode();  // Null
  static ConfigNode scalar(std::string value, SourceLoc loc = {}, bool quoted = false);
  static ConfigNode sequence(SourceLoc loc = {});
  static ConfigNode map(SourceLoc loc = {});
  static ConfigNode null(SourceLoc loc = {});

  Kind kind() const noexcept { return kind_; }
  bool is_null() const noexcept { return kind_ == Kind::Null; }
  bool is_scalar() const noexcept { return kind_ == Kind::Scalar; }
  bool is_sequence() const noexcept { return kind_ == Kind::Sequence; }
  bool is_map() const noexcept { return kind_ == Kind::Map; }
  const SourceLoc& loc() const noexcept { return loc_; }
  void set_loc(SourceLoc loc) { loc_ = std::move(loc); }
  bool quoted() const noexcept { return quoted_; }  // scalar was written in quotes in YAML
  // The map key this value sits under ("width"; "dims[2]" for list elements; empty at the root),
  // kept up to date by set()/push_back() so conversion errors can name the key.
  const std::string& key() const noexcept { return key_; }

  // Map access. Keys keep insertion order (what `config resolve` prints).
  bool has(const std::string& key) const;
  const ConfigNode& at(const std::string& key) const;  // throws Error "file:line: missing key 'k'"
  ConfigNode& at(const std::string& key);
  const ConfigNode* find(const std::string& key) const;  // nullptr if absent or not a map
  ConfigNode* find(const std::string& key);
  ConfigNode& set(const std::string& key, ConfigNode value);  // insert or replace, keeps order
  ConfigNode& set(const std::string& key, ConfigNode value, SourceLoc key_loc);  // same, key at key_loc
  bool erase(const std::string& key);
  const std::vector<std::pair<std::string, ConfigNode>>& items() const;  // map entries
  std::vector<std::string> keys() const;
  // Location of a map key itself (for "unknown key" errors); falls back to the value's location.
  SourceLoc key_loc(const std::string& key) const;

  // Sequence access.
  size_t size() const noexcept;  // entries of a map or sequence; 0 otherwise
  const ConfigNode& operator[](size_t i) const;  // throws Error when out of range
  ConfigNode& operator[](size_t i);
  ConfigNode& push_back(ConfigNode value);
  const std::vector<ConfigNode>& elements() const;

  // Scalar conversions. Each throws vtla::Error naming loc() and the expected type on mismatch.
  const std::string& as_string() const;
  int64_t as_int() const;
  double as_float() const;  // accepts ints too; also .inf/.nan per YAML
  bool as_bool() const;     // true/false/yes/no/on/off (YAML 1.1 as yaml-cpp)
  std::vector<int64_t> as_int_list() const;
  std::vector<double> as_float_list() const;
  std::vector<std::string> as_string_list() const;

  // Typed lookups with a default when the key is absent (map nodes only).
  int64_t get_int(const std::string& key, int64_t fallback) const;
  double get_float(const std::string& key, double fallback) const;
  bool get_bool(const std::string& key, bool fallback) const;
  std::string get_string(const std::string& key, const std::string& fallback) const;

  // Dotted path access: "policy.encoders.0.width" (numbers index sequences).
  const ConfigNode* find_path(const std::string& dotted) const;

  // Value equality, ignoring locations and map key order. Scalars compare by text and by the YAML
  // type they resolve to, so "5" (quoted) != 5 (plain) and an unquoted null word equals a Null node.
  friend VTLA_CORE_API bool operator==(const ConfigNode& a, const ConfigNode& b);
  friend bool operator!=(const ConfigNode& a, const ConfigNode& b) { return !(a == b); }

 private:
  Kind kind_ = Kind::Null;
  std::string scalar_;
  bool quoted_ = false;
  std::vector<ConfigNode> seq_;
  std::vector<std::pair<std::string, ConfigNode>> map_;
  std::vector<SourceLoc> key_locs_;  // parallel to map_
  SourceLoc loc_;
  std::string key_;  // see key()
  friend class ConfigNodeBuilder;
};

// Parses one YAML document (no `base:` processing). `name` is used in locations.
VTLA_CORE_API ConfigNode parse_yaml(const std::string& text, const std::string& name = "<memory>");
VTLA_CORE_API ConfigNode parse_yaml_file(const std::string& path);

// Deep merge: maps merge recursively, everything else in `over` replaces `base`.
VTLA_CORE_API ConfigNode merge(const ConfigNode& base, const ConfigNode& over);

// Applies one override "a.b.c=value" (value parsed as YAML, so lists/maps work: "a.l=[1,2]").
// Creates missing maps along the path; numeric path parts index existing sequences.
VTLA_CORE_API void apply_override(ConfigNode& root, const std::string& assignment);

// Loads a file, resolving `base:` chains (relative to each file; cycle and missing-file errors
// name the chain), removes the `base` key, then applies the overrides in order. Each value keeps
// the file it came from in loc(), which is what resolve_config_path() resolves against.
// `scale` (e.g. "paper"): every base entry `.../scales/<name>.yaml` in the chain is replaced by
// `.../scales/<scale>.yaml`, so one variant file serves every scale (`--scale`); an Error when the
// chain has no scale file or the scale does not exist (listing those that do).
VTLA_CORE_API ConfigNode load_config(const std::string& path, const std::vector<std::string>& overrides = {},
                                     const std::string& scale = "");

// Emits the tree as YAML (block style, insertion order) — what `vtla config resolve` prints.
VTLA_CORE_API std::string to_yaml(const ConfigNode& node);

// Resolves a path-valued config entry: absolute paths stay; a relative path is tried relative to
// the directory of the file that defined the value, then to each of `search_dirs`. Throws Error
// naming the key's location and every place tried when nothing exists.
VTLA_CORE_API std::string resolve_config_path(const ConfigNode& value, const std::vector<std::string>& search_dirs = {});

}  // namespace vtla
