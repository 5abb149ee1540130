// Replays every committed fuzz input (tests/fuzz/corpus/<target>/, tests/fuzz/regressions/<target>/)
// through its harness, as built by the main compiler: each must return, within the per-input time
// libFuzzer allows (2 s; more under sanitizers), with nothing escaping but the vtla::Error the
// harness expects. The regressions are the inputs that once crashed, hung or blew up memory.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

namespace fs = std::filesystem;

extern "C" {
int vtla_fuzz_safetensors(const uint8_t*, size_t);
int vtla_fuzz_config(const uint8_t*, size_t);
int vtla_fuzz_urdf(const uint8_t*, size_t);
int vtla_fuzz_layout(const uint8_t*, size_t);
int vtla_fuzz_forces_csv(const uint8_t*, size_t);
int vtla_fuzz_episode(const uint8_t*, size_t);
int vtla_fuzz_objtac(const uint8_t*, size_t);
int vtla_fuzz_wire(const uint8_t*, size_t);
#ifdef VTLA_FUZZ_REPLAY_TASK
int vtla_fuzz_task(const uint8_t*, size_t);
#endif
}

namespace {

struct Target {
  const char* name;
  int (*run)(const uint8_t*, size_t);
};

const Target kTargets[] = {
    {"safetensors", vtla_fuzz_safetensors}, {"config", vtla_fuzz_config}, {"urdf", vtla_fuzz_urdf},
    {"layout", vtla_fuzz_layout},           {"forces_csv", vtla_fuzz_forces_csv}, {"episode", vtla_fuzz_episode},
    {"objtac", vtla_fuzz_objtac},           {"wire", vtla_fuzz_wire},
#ifdef VTLA_FUZZ_REPLAY_TASK
    {"task", vtla_fuzz_task},
#endif
};

#if defined(__SANITIZE_ADDRESS__)
constexpr double kSecondsPerInput = 10.0;  // ASan + UBSan builds run several times slower
#else
constexpr double kSecondsPerInput = 2.0;   // scripts/fuzz's -timeout
#endif

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string()[0] != '.') out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

class FuzzReplay : public ::testing::TestWithParam<Target> {};

TEST_P(FuzzReplay, CorpusAndRegressionsRunClean) {
  const Target& t = GetParam();
  const fs::path root(VTLA_FUZZ_DIR);
  const std::vector<fs::path> corpus = files_in(root / "corpus" / t.name);
  ASSERT_FALSE(corpus.empty()) << "no seed inputs in " << (root / "corpus" / t.name);
  std::vector<fs::path> inputs = corpus;
  for (const fs::path& p : files_in(root / "regressions" / t.name)) inputs.push_back(p);
  for (const fs::path& p : inputs) {
    std::ifstream in(p, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto start = std::chrono::steady_clock::now();
    try {
      t.run(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    } catch (const std::exception& e) {
      ADD_FAILURE() << p << ": the harness let through " << e.what();
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(seconds, kSecondsPerInput) << p << " took " << seconds << " s";
  }
  RecordProperty("inputs", static_cast<int>(inputs.size()));
}

INSTANTIATE_TEST_SUITE_P(Targets, FuzzReplay, ::testing::ValuesIn(kTargets),
                         [](const ::testing::TestParamInfo<Target>& info) { return std::string(info.param.name); });

}  // namespace
