#pragma once
// Helpers the synthetic-ObjTac tests share: a file's bytes, for byte-for-byte comparisons of
// generated data.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace vtla::test {

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace vtla::test
