#pragma once
// What the fuzz harnesses share: a private scratch folder for the files a parser must read from
// disk, the multi-file input split, and the repository's own files (layouts, key maps) that some
// harnesses load once. Header-only: the libFuzzer build (tests/fuzz/CMakeLists.txt) and the replay
// test of the main build (tests/unit/fuzz_replay) both compile it.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <vector>

#ifndef VTLA_SOURCE_DIR
#error "VTLA_SOURCE_DIR (the repository root) must be defined"
#endif

namespace vtla::fuzz {

// A folder only this process writes to: /dev/shm/vtla-fuzz-<pid> when /dev/shm exists (the files
// never touch a disk), else $TMPDIR. Removed at exit.
inline const std::filesystem::path& scratch_dir() {
  static const std::filesystem::path dir = [] {
    namespace fs = std::filesystem;
    std::error_code ec;
    const fs::path base = fs::is_directory("/dev/shm", ec) ? fs::path("/dev/shm") : fs::temp_directory_path();
    fs::path d = base / ("vtla-fuzz-" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::atexit([] {
      std::error_code ignored;
      fs::remove_all(scratch_dir(), ignored);
    });
    return d;
  }();
  return dir;
}

// Writes `bytes` to scratch_dir()/relative (creating folders) and returns the full path.
inline std::string write_scratch(const std::string& relative, std::string_view bytes) {
  const std::filesystem::path p = scratch_dir() / relative;
  std::filesystem::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return p.string();
}

// The separator line between the files of a multi-file input (a config and its base, a meta.yaml
// and a trial's streams): "\n--8<--\n". The dictionaries hold it, so the fuzzer can add or drop files.
inline constexpr std::string_view kFileSeparator = "\n--8<--\n";

// Splits an input into at most `max_parts` files at kFileSeparator; the last part keeps the rest.
inline std::vector<std::string_view> split_files(const uint8_t* data, size_t size, size_t max_parts) {
  std::vector<std::string_view> parts;
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  while (parts.size() + 1 < max_parts) {
    const size_t at = rest.find(kFileSeparator);
    if (at == std::string_view::npos) break;
    parts.push_back(rest.substr(0, at));
    rest.remove_prefix(at + kFileSeparator.size());
  }
  parts.push_back(rest);
  return parts;
}

// A file of the repository (configs/sensors/paxini_gripper.yaml, ...).
inline std::string source_file(const std::string& relative) { return std::string(VTLA_SOURCE_DIR) + "/" + relative; }

}  // namespace vtla::fuzz
