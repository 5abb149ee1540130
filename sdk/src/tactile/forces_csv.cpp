// Per-taxel forces from CSV (`pad,taxel,fx,fy,fz`, newtons): strict, so a recording that lost a
// pad or a taxel is rejected with its file and line instead of silently reading as zero force.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "vtla/core/bounded_read.hpp"
#include "vtla/core/error.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla::tactile {

namespace {

// A forces CSV holds one row per taxel: a 10^5-taxel layout is ~4 MB. The file is refused on its
// size before it is read, and on its line count (blank lines included) while it is parsed.
constexpr uint64_t kMaxForcesCsvBytes = 16ull << 20;
constexpr int kMaxForcesCsvLines = 1000000;

std::string trim(const std::string& s) {
  size_t b = s.find_first_not_of(" \t\r"), e = s.find_last_not_of(" \t\r");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

std::vector<std::string> split_fields(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream in(line);
  while (std::getline(in, cur, ',')) out.push_back(trim(cur));
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

TactileFrame parse_forces_csv(const std::string& text, const std::string& name, const TactileLayout& layout) {
  TactileFrame frame = layout.zero_frame();
  // seen[p][t]: the line that gave pad p's taxel t (0 = not yet).
  std::vector<std::vector<int>> seen;
  for (const auto& p : layout.pads) seen.emplace_back(static_cast<size_t>(p.taxels()), 0);

  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  bool header = false;
  while (std::getline(in, line)) {
    if (++lineno > kMaxForcesCsvLines)
      throw Error(name, "refused: more than " + std::to_string(kMaxForcesCsvLines) +
                            " lines, the limit for one forces CSV (one row per taxel)");
    const std::string at = name + ":" + std::to_string(lineno);
    if (trim(line).empty()) continue;
    std::vector<std::string> f = split_fields(line);
    if (!header) {
      if (f != std::vector<std::string>{"pad", "taxel", "fx", "fy", "fz"})
        throw Error(at, "expected the header 'pad,taxel,fx,fy,fz', got '" + trim(line) + "'");
      header = true;
      continue;
    }
    if (f.size() != 5) throw Error(at, "expected 5 fields pad,taxel,fx,fy,fz, got " + std::to_string(f.size()));
    const std::string& pad = f[0];
    int p = layout.pad_index(pad);
    if (p < 0) {
      std::string known;
      for (const auto& g : layout.pads) known += (known.empty() ? "" : ", ") + g.name;
      throw Error(at, "unknown pad '" + pad + "' (layout '" + layout.name + "' has " + known + ")");
    }
    const int n = layout.pads[p].taxels();
    char* end = nullptr;
    errno = 0;
    long t = std::strtol(f[1].c_str(), &end, 10);
    if (f[1].empty() || *end != '\0' || errno == ERANGE)
      throw Error(at, "pad '" + pad + "': taxel '" + f[1] + "' is not an integer");
    if (t < 0 || t >= n)
      throw Error(at, "pad '" + pad + "': taxel " + f[1] + " out of range 0.." + std::to_string(n - 1));
    const std::string who = "pad '" + pad + "' taxel " + std::to_string(t);
    if (seen[p][t]) throw Error(at, who + " appears twice (first on line " + std::to_string(seen[p][t]) + ")");
    double v[3];
    for (int a = 0; a < 3; ++a) {
      const std::string& s = f[2 + a];
      const char* axis = a == 0 ? "fx" : a == 1 ? "fy" : "fz";
      end = nullptr;
      v[a] = std::strtod(s.c_str(), &end);
      if (s.empty() || *end != '\0') throw Error(at, who + ": " + axis + " '" + s + "' is not a number");
      if (!std::isfinite(v[a])) throw Error(at, who + ": " + axis + " is not finite (" + s + ")");
    }
    frame.pads[p][t] = {v[0], v[1], v[2]};
    seen[p][t] = lineno;
  }
  if (!header) throw Error(name, "empty; expected the header 'pad,taxel,fx,fy,fz' and one row per taxel");

  for (size_t p = 0; p < layout.pads.size(); ++p) {
    size_t missing = 0, first = 0;
    for (size_t t = seen[p].size(); t-- > 0;)
      if (!seen[p][t]) {
        ++missing;
        first = t;
      }
    if (missing == seen[p].size())
      throw Error(name, "pad '" + layout.pads[p].name + "' is missing (layout '" + layout.name + "' needs its " +
                            std::to_string(missing) + " taxels)");
    if (missing)
      throw Error(name, "pad '" + layout.pads[p].name + "' taxel " + std::to_string(first) + " is missing" +
                            (missing > 1 ? " (" + std::to_string(missing) + " taxels missing in all)" : std::string()));
  }
  return frame;
}

TactileFrame read_forces_csv(const std::string& path, const TactileLayout& layout) {
  const std::optional<std::string> text = read_file_bounded(path, kMaxForcesCsvBytes, path, "one forces CSV");
  if (!text) throw Error(path, "cannot open forces CSV");
  return parse_forces_csv(*text, path, layout);
}

}  // namespace vtla::tactile
