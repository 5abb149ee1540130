#include "vtla/core/config_dirs.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace vtla {

namespace fs = std::filesystem;

std::vector<std::string> split_search_path(const std::string& list) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start <= list.size()) {
    size_t end = list.find(':', start);
    if (end == std::string::npos) end = list.size();
    if (end > start) out.push_back(list.substr(start, end - start));
    start = end + 1;
  }
  return out;
}

std::vector<std::string> default_config_dirs() {
  std::vector<std::string> dirs;
  auto add = [&](const fs::path& p) {
    if (p.empty()) return;
    std::error_code ec;
    fs::path c = fs::weakly_canonical(p, ec);
    std::string s = (ec ? p : c).string();
    if (std::find(dirs.begin(), dirs.end(), s) == dirs.end()) dirs.push_back(s);
  };
  if (const char* env = std::getenv("VTLA_CONFIG_PATH"))
    for (const auto& d : split_search_path(env)) add(d);
  Dl_info info{};
  if (dladdr(reinterpret_cast<void*>(&default_config_dirs), &info) && info.dli_fname) {
    fs::path libdir = fs::absolute(info.dli_fname).parent_path();
    fs::path installed = libdir.parent_path() / "share" / "vtla" / "configs";
    if (fs::is_directory(installed)) add(installed);
  }
#ifdef VTLA_INSTALL_CONFIG_DIR
  if (fs::is_directory(VTLA_INSTALL_CONFIG_DIR)) add(VTLA_INSTALL_CONFIG_DIR);
#endif
#ifdef VTLA_SOURCE_CONFIG_DIR
  if (fs::is_directory(VTLA_SOURCE_CONFIG_DIR)) add(VTLA_SOURCE_CONFIG_DIR);
#endif
  return dirs;
}

}  // namespace vtla
