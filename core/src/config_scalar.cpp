// The scalar grammar the config system uses (a strict subset of YAML 1.1/1.2 core, see
// docs/configs.md) and the wording of "where" / "got ..." in config error messages.
#include <cctype>
#include <charconv>
#include <cstdio>
#include <limits>
#include <string>

#include "config_detail.hpp"
#include "utf8.hpp"

namespace vtla::detail {
namespace {

std::string lower(std::string_view text) {
  std::string out(text);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool is_digit(char c) { return c >= '0' && c <= '9'; }

// [+-]? digits ('.' digits?)? | [+-]? '.' digits, then an optional exponent e[+-]?digits.
bool is_decimal_float(std::string_view s) {
  size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  size_t mantissa_digits = 0;
  while (i < s.size() && is_digit(s[i])) ++i, ++mantissa_digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && is_digit(s[i])) ++i, ++mantissa_digits;
  }
  if (mantissa_digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    size_t exponent_digits = 0;
    while (i < s.size() && is_digit(s[i])) ++i, ++exponent_digits;
    if (exponent_digits == 0) return false;
  }
  return i == s.size();
}

}  // namespace

IntParse parse_int(std::string_view text, int64_t& out) {
  std::string_view digits = text;
  if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
  const size_t first_digit = (!digits.empty() && digits.front() == '-') ? 1 : 0;
  if (digits.size() == first_digit) return IntParse::NotInt;
  for (size_t i = first_digit; i < digits.size(); ++i)
    if (!is_digit(digits[i])) return IntParse::NotInt;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), out);
  if (ec == std::errc::result_out_of_range) return IntParse::Overflow;
  return (ec == std::errc() && end == digits.data() + digits.size()) ? IntParse::Ok : IntParse::NotInt;
}

bool parse_float(std::string_view text, double& out) {
  const std::string l = lower(text);
  if (l == ".inf" || l == "+.inf" || l == "-.inf") {
    out = (l[0] == '-' ? -1 : 1) * std::numeric_limits<double>::infinity();
    return true;
  }
  if (l == ".nan") {
    out = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (!is_decimal_float(text)) return false;
  std::string_view body = text;
  if (body.front() == '+') body.remove_prefix(1);
  const auto [end, ec] = std::from_chars(body.data(), body.data() + body.size(), out);
  return ec == std::errc() && end == body.data() + body.size();
}

bool parse_bool(std::string_view text, bool& out) {
  const std::string l = lower(text);
  const bool is_true = l == "true" || l == "yes" || l == "on";
  const bool is_false = l == "false" || l == "no" || l == "off";
  if (is_true || is_false) out = is_true;
  return is_true || is_false;
}

bool is_null_word(std::string_view text) {
  return text.empty() || text == "~" || text == "null" || text == "Null" || text == "NULL";
}

ScalarType plain_type(std::string_view text) {
  if (is_null_word(text)) return ScalarType::Null;
  bool b = false;
  if (parse_bool(text, b)) return ScalarType::Bool;
  int64_t i = 0;
  if (parse_int(text, i) != IntParse::NotInt) return ScalarType::Int;  // an overflowing int is still an int
  double d = 0;
  if (parse_float(text, d) || is_decimal_float(text)) return ScalarType::Float;
  return ScalarType::String;
}

ScalarType value_type(const ConfigNode& node) {
  if (node.is_null()) return ScalarType::Null;
  if (node.quoted()) return ScalarType::String;
  return plain_type(node.as_string());
}

bool may_read_as_non_string(std::string_view text) {
  if (plain_type(text) != ScalarType::String) return true;
  const std::string l = lower(text);
  if (l == "y" || l == "n" || l == "inf" || l == "nan" || l == "<<" || l == "=") return true;
  const size_t first = (!text.empty() && (text[0] == '+' || text[0] == '-' || text[0] == '.')) ? 1 : 0;
  return first < text.size() && is_digit(text[first]);  // 0x1F, 1_000, 1:30, 2024-01-01, 1.2.3 ...
}

// Code points YAML reads as line breaks or strips (NEL U+0085 and the other C1 controls, LS
// U+2028, PS U+2029, the byte order mark U+FEFF): a plain scalar holding one does not read back.
bool yaml_special(int32_t cp) { return (cp >= 0x80 && cp <= 0x9f) || cp == 0x2028 || cp == 0x2029 || cp == 0xfeff; }

bool plain_safe(std::string_view s) {
  if (s.empty() || s.front() == ' ' || s.back() == ' ' || s.back() == ':') return false;
  for (size_t i = 0; i < s.size();) {
    const CodePoint cp = decode_utf8(s, i);
    if (cp.value < 0 || yaml_special(cp.value)) return false;
    i += cp.length;
  }
  for (char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) return false;
    if (c == '[' || c == ']' || c == '{' || c == '}' || c == ',') return false;
  }
  static const std::string_view kIndicators = "!&*|>'\"%@`#";
  if (kIndicators.find(s.front()) != std::string_view::npos) return false;
  if ((s.front() == '-' || s.front() == '?' || s.front() == ':') && (s.size() == 1 || s[1] == ' ')) return false;
  return s.find(": ") == std::string_view::npos && s.find(" #") == std::string_view::npos;
}

std::string double_quoted(std::string_view text) {
  std::string out = "\"";
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (static_cast<unsigned char>(c) >= 0x80) {
      const CodePoint cp = decode_utf8(text, i);
      if (cp.value >= 0 && yaml_special(cp.value)) {
        char buf[8];
        std::snprintf(buf, sizeof buf, cp.value <= 0xff ? "\\x%02x" : "\\u%04x", static_cast<unsigned>(cp.value));
        out += buf;
        i += cp.length - 1;
        continue;
      }
    }
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string where(const ConfigNode& node) {
  std::string out;
  const std::string loc = node.loc().str();
  if (!loc.empty()) out += loc + ": ";
  if (!node.key().empty()) {
    if (node.key().front() == '[')
      out += "element " + node.key() + ": ";
    else
      out += "key '" + node.key() + "': ";
  }
  return out;
}

std::string describe(const ConfigNode& node) {
  switch (node.kind()) {
    case ConfigNode::Kind::Null: return "null";
    case ConfigNode::Kind::Map: return node.size() == 0 ? "an empty map" : "a map";
    case ConfigNode::Kind::Sequence: return "a list of " + std::to_string(node.size());
    case ConfigNode::Kind::Scalar: break;
  }
  std::string out = double_quoted(node.as_string());
  if (node.quoted() && plain_type(node.as_string()) != ScalarType::String) out += " (quoted, so a string)";
  return out;
}

bool is_file_source(const SourceLoc& loc) {
  return !loc.file.empty() && loc.file.front() != '<' && loc.file.rfind("--set ", 0) != 0;
}

}  // namespace vtla::detail
