#include "vtla/core/bounded_read.hpp"

#include <sys/stat.h>

#include <fstream>

#include "vtla/core/error.hpp"

namespace vtla {

std::optional<std::string> read_file_bounded(const std::string& path, uint64_t max_bytes, const std::string& context,
                                             const std::string& what) {
  auto too_big = [&](const std::string& size) {
    return Error(context, "refused: the file is " + size + " bytes, over the " + std::to_string(max_bytes) +
                              "-byte limit for " + what);
  };
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode) && static_cast<uint64_t>(st.st_size) > max_bytes)
    throw too_big(std::to_string(st.st_size));
  std::ifstream in(path, std::ios::binary);
  if (!in) return std::nullopt;
  std::string text;
  if (S_ISREG(st.st_mode)) text.reserve(static_cast<size_t>(st.st_size));
  char buf[1 << 16];
  while (in.read(buf, sizeof(buf)) || in.gcount() > 0) {
    text.append(buf, static_cast<size_t>(in.gcount()));
    if (text.size() > max_bytes) throw too_big("more than " + std::to_string(max_bytes));
  }
  if (in.bad()) throw Error(context, "read error");
  return text;
}

}  // namespace vtla
