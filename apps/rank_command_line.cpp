// The command line each local rank of `--nproc N` runs (commands.hpp).
#include <unistd.h>

#include <climits>
#include <fstream>
#include <iterator>

#include "commands.hpp"
#include "vtla/core/error.hpp"

namespace vtla::cli {

std::vector<std::string> rank_command_line() {
  std::ifstream in("/proc/self/cmdline", std::ios::binary);
  const std::string all((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> args;
  for (size_t start = 0; start < all.size();) {
    const size_t end = all.find('\0', start);
    args.push_back(all.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (args.empty()) throw Error("--nproc", "cannot read this process's command line (/proc/self/cmdline)");
  char exe[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n > 0) args[0] = std::string(exe, static_cast<size_t>(n));
  std::vector<std::string> out{args[0]};
  for (size_t i = 1; i < args.size(); ++i) {
    if (args[i] == "--nproc") {
      ++i;  // and its value
      continue;
    }
    if (args[i].rfind("--nproc=", 0) == 0) continue;
    out.push_back(args[i]);
  }
  return out;
}

}  // namespace vtla::cli
