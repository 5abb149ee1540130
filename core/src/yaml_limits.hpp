#pragma once
// Limits on one YAML document, checked by streaming the text through yaml-cpp's event parser
// before any node tree is built: a hostile file is refused in milliseconds and in kilobytes, not
// after the expansion it asks for has been allocated. Internal to libvtla_core.
#include <cstddef>
#include <cstdint>
#include <string>

namespace vtla::detail {

// Real configs, tasks, layouts and weight maps hold at most a few thousand values; parsing one
// value costs ~0.7 KB (yaml-cpp's tree plus the ConfigNode), so the limit bounds a document at
// ~150 MB while leaving a 100x margin over the largest real file.
constexpr size_t kMaxYamlValues = 200000;  // keys, scalars, lists and maps, aliases counted as expanded
constexpr size_t kMaxYamlDepth = 200;      // nesting of lists and maps
// The file itself, read into memory whole before parsing (the largest shipped YAML is 8 KB).
constexpr uint64_t kMaxYamlFileBytes = 16ull << 20;

// A limit the document breaks; the mark is yaml-cpp's (0-based line and column).
struct YamlLimitExceeded {
  int line = -1, column = -1;
  std::string what;  // "refused: ... the limit for one config"
};

// Throws YamlLimitExceeded when `text` (its first document, as YAML::Load reads it) expands to
// more than kMaxYamlValues values, nests deeper than kMaxYamlDepth, holds an alias to a node
// that contains it, or (not being UTF-16/32) is not valid UTF-8; YAML::Exception when it is
// malformed.
void check_yaml_limits(const std::string& text);

}  // namespace vtla::detail
