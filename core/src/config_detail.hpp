#pragma once
// Internals shared by the config sources (config.cpp, config_scalar.cpp, config_yaml.cpp,
// config_load.cpp, param_schema.cpp). Not installed: nothing outside libvtla_core sees this.
#include <cstdint>
#include <string>
#include <string_view>

#include "vtla/core/config.hpp"

namespace vtla {

// Privileged edits of ConfigNode that the public API deliberately does not offer.
class ConfigNodeBuilder {
 public:
  // Gives `node` and everything below it (values and map keys) the location `loc`.
  static void relocate(ConfigNode& node, const SourceLoc& loc);
  // Sets the key() of a value placed under `label`, and of its list elements as label[i].
  static void relabel(ConfigNode& node, const std::string& label);
  // Replaces element i of a sequence, labelling the new element like the old one.
  static void set_element(ConfigNode& seq, size_t i, ConfigNode value);
};

namespace detail {

// --- Scalar grammar (config_scalar.cpp). The YAML type a plain (unquoted) scalar resolves to. ---
enum class ScalarType { Null, Bool, Int, Float, String };
enum class IntParse { Ok, NotInt, Overflow };

IntParse parse_int(std::string_view text, int64_t& out);  // [+-]digits, decimal only
bool parse_float(std::string_view text, double& out);      // decimal/exponent, [+-].inf, .nan
bool parse_bool(std::string_view text, bool& out);         // true/false/yes/no/on/off, any case
bool is_null_word(std::string_view text);                  // "", ~, null, Null, NULL
ScalarType plain_type(std::string_view text);
// The type a node holds: Null for Null nodes and unquoted null words, String for quoted scalars,
// plain_type() otherwise. Only meaningful for Null and Scalar nodes.
ScalarType value_type(const ConfigNode& node);
// Broader than plain_type(): true when some YAML reader (1.1 or 1.2) might take this plain text
// for a non-string (y/n, hex, dates, sexagesimal ...). Used to decide when to quote on output.
bool may_read_as_non_string(std::string_view text);
// True when the text can be written as a plain scalar in block context and read back verbatim.
bool plain_safe(std::string_view text);
// Double-quoted YAML string with escapes: "a\"b\n".
std::string double_quoted(std::string_view text);

// --- Messages (config_scalar.cpp). ---
// "file:line:col: key 'width': " for a node (either part may be absent, then "").
std::string where(const ConfigNode& node);
// What a node is, for "got ...": "\"abc\"", "\"5\" (quoted, so a string)", "null", "a map", "a list of 3".
std::string describe(const ConfigNode& node);
// True when loc names a file on disk (not "--set ...", "<memory>", "<default of ...>").
bool is_file_source(const SourceLoc& loc);

// --- YAML text (config_yaml.cpp). ---
// Parses a YAML value that has no file of its own (a `--set` value, a declared default) and gives
// every node `loc`. A syntax error is an Error "<loc>: malformed value '<text>': <reason>".
ConfigNode parse_yaml_value(const std::string& text, const SourceLoc& loc);

}  // namespace detail
}  // namespace vtla
