#pragma once
// Strict UTF-8 decoding for the YAML front end: YAML text is Unicode, so a config with bytes that
// are not UTF-8 cannot be printed back (to_yaml) as the same tree. Internal to libvtla_core.
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace vtla::detail {

// The code point starting at text[i] and its length in bytes; {-1, 1} for an invalid byte
// (a stray continuation byte, a truncated sequence, an overlong form, a surrogate, > U+10FFFF).
struct CodePoint {
  int32_t value;
  size_t length;
};
CodePoint decode_utf8(std::string_view text, size_t i);

// The offset of the first byte that does not start a valid UTF-8 sequence, or npos.
size_t first_invalid_utf8(std::string_view text);

}  // namespace vtla::detail
