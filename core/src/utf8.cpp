// Strict UTF-8 decoding (utf8.hpp), as RFC 3629 defines the encoding.
#include "utf8.hpp"

#include <string_view>

namespace vtla::detail {

CodePoint decode_utf8(std::string_view text, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char lead = byte(i);
  if (lead < 0x80) return {lead, 1};
  size_t length = 0;
  int32_t value = 0, min = 0;
  if ((lead & 0xe0) == 0xc0) length = 2, value = lead & 0x1f, min = 0x80;
  else if ((lead & 0xf0) == 0xe0) length = 3, value = lead & 0x0f, min = 0x800;
  else if ((lead & 0xf8) == 0xf0) length = 4, value = lead & 0x07, min = 0x10000;
  else return {-1, 1};
  if (i + length > text.size()) return {-1, 1};
  for (size_t k = 1; k < length; ++k) {
    if ((byte(i + k) & 0xc0) != 0x80) return {-1, 1};
    value = (value << 6) | (byte(i + k) & 0x3f);
  }
  if (value < min || value > 0x10ffff || (value >= 0xd800 && value <= 0xdfff)) return {-1, 1};
  return {value, length};
}

size_t first_invalid_utf8(std::string_view text) {
  for (size_t i = 0; i < text.size();) {
    const CodePoint cp = decode_utf8(text, i);
    if (cp.value < 0) return i;
    i += cp.length;
  }
  return std::string_view::npos;
}

}  // namespace vtla::detail
