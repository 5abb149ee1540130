#include <cerrno>
#include <cmath>
#include <cstdlib>

#include "commands.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/registry.hpp"

namespace vtla::cli {

PluginRegistry& default_registry() {
  static PluginRegistry* registry = [] {
    auto* r = new PluginRegistry();  // never destroyed: plugin libraries stay loaded until exit
    r->load_default();
    return r;
  }();
  return *registry;
}

std::vector<std::string> split_list(const std::string& text) {
  std::vector<std::string> out;
  size_t b = 0;
  while (b <= text.size()) {
    size_t e = text.find(',', b);
    if (e == std::string::npos) e = text.size();
    if (e > b) out.push_back(text.substr(b, e - b));
    b = e + 1;
  }
  return out;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& what) {
  std::vector<double> out;
  size_t start = 0;
  while (start <= text.size()) {
    size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    std::string item = text.substr(start, end - start);
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    char* stop = nullptr;
    errno = 0;
    double v = item.empty() ? 0.0 : std::strtod(item.c_str(), &stop);
    if (item.empty() || errno != 0 || *stop != '\0' || !std::isfinite(v))
      throw Error(what, "'" + item + "' is not a finite number (in '" + text + "')");
    out.push_back(v);
    start = end + 1;
  }
  return out;
}

}  // namespace vtla::cli
