// URDF document limits (urdf_limits.hpp): a size check before reading, and a count of start tags
// on the raw text before tinyxml builds its DOM.
#include "vtla/core/urdf_limits.hpp"

#include <cstring>

#include "vtla/core/bounded_read.hpp"
#include "vtla/core/error.hpp"

namespace vtla {
namespace {

bool is_name_start(char c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || c == '_' || c == ':'; }
bool ends_name(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '/' || c == '>'; }

// Whether the start tag at text[lt] ('<') is exactly <name ...>.
bool tag_is(const std::string& text, size_t lt, const char* name) {
  const size_t n = std::strlen(name);
  return text.compare(lt + 1, n, name) == 0 && lt + 1 + n < text.size() && ends_name(text[lt + 1 + n]);
}

// Counting stops at the first tag over a limit, so the message gives the limit, not the total.
std::string too_many(const char* what, size_t limit) {
  return "refused: more than " + std::to_string(limit) + " " + what + ", the limit for one robot description";
}

}  // namespace

std::string read_urdf_file(const std::string& path) {
  const std::string ctx = "URDF '" + path + "'";
  std::optional<std::string> text = read_file_bounded(path, kMaxUrdfBytes, ctx, "a robot description");
  if (!text) throw Error(ctx, "cannot open the file for reading");
  return std::move(*text);
}

void check_urdf_limits(const std::string& text, const std::string& source_name) {
  const std::string ctx = "URDF '" + source_name + "'";
  size_t elements = 0, links = 0, joints = 0;
  for (size_t lt = text.find('<'); lt != std::string::npos; lt = text.find('<', lt + 1)) {
    if (lt + 1 >= text.size() || !is_name_start(text[lt + 1])) continue;  // </x>, <!-- -->, <?xml ?>
    if (++elements > kMaxUrdfElements) throw Error(ctx, too_many("XML elements", kMaxUrdfElements));
    if (tag_is(text, lt, "link") && ++links > kMaxUrdfLinks)
      throw Error(ctx, too_many("<link> elements", kMaxUrdfLinks));
    if (tag_is(text, lt, "joint") && ++joints > kMaxUrdfJoints)
      throw Error(ctx, too_many("<joint> elements", kMaxUrdfJoints));
  }
}

}  // namespace vtla
