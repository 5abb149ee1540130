#include "hostile_case.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

namespace vtla::test {
namespace {

struct Row {
  std::string name, limit, end;
  double seconds;
  double peak_mib, above_mib;
  std::string message;
};

std::vector<Row>& rows() {
  static std::vector<Row> r;
  return r;
}

std::string cell(std::string text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out.size() > 400 ? out.substr(0, 397) + "..." : out;
}

std::string fixed(double v, int digits) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(digits) << v;
  return os.str();
}

// Writes the table at the end of the test program, when VTLA_LIMITS_REPORT names a file.
class ReportWriter : public ::testing::Environment {
 public:
  void TearDown() override {
    const char* path = std::getenv("VTLA_LIMITS_REPORT");
    if (!path || !*path) return;
    std::ofstream out(path, std::ios::trunc);
    out << "Baseline peak memory: " << fixed(library_baseline_kib() / 1024.0, 1) << " MiB (a forked child of the test "
        << "that does nothing); `vtla` " << fixed(cli_baseline_kib() / 1024.0, 1)
        << " MiB (resolving a small valid config). Bounds: " << kLibraryTimeBoundS << " s (library), " << kCliTimeBoundS
        << " s (CLI), " << kMemoryBoundMiB << " MiB above the baseline.\n\n";
    out << "| case | limit | outcome | time [s] | peak memory [MiB] | above baseline [MiB] | message |\n";
    out << "|---|---|---|---:|---:|---:|---|\n";
    for (const Row& r : rows())
      out << "| " << cell(r.name) << " | " << cell(r.limit) << " | " << r.end << " | " << fixed(r.seconds, 3) << " | "
          << fixed(r.peak_mib, 1) << " | " << fixed(r.above_mib, 1) << " | `" << cell(r.message) << "` |\n";
  }
};
[[maybe_unused]] const auto* const kReport = ::testing::AddGlobalTestEnvironment(new ReportWriter);

void check(const HostileCase& c, const ChildRun& run, bool cli, long baseline_kib, bool refused = true) {
  const double above = (run.peak_rss_kib - baseline_kib) / 1024.0;
  std::string message = run.output;
  while (!message.empty() && (message.back() == '\n' || message.back() == '\r')) message.pop_back();
  if (cli && message.rfind('\n') != std::string::npos) message = message.substr(message.rfind('\n') + 1);
  // Paths in the report as a reader would see them: files by name, the build tree as build/.
  for (const auto& [from, to] : {std::pair<std::string, std::string>{scratch_dir() + "/", ""}, {VTLA_BINARY_DIR, "build"}})
    for (size_t at; (at = message.find(from)) != std::string::npos;) message.replace(at, from.size(), to);
  rows().push_back(Row{c.name, c.limit, end_name(run.end), run.seconds, run.peak_rss_kib / 1024.0, above, message});
  SCOPED_TRACE(c.name);
  if (cli) {
    EXPECT_EQ(run.end, ChildRun::End::Exited) << end_name(run.end) << ": " << run.output;
    EXPECT_EQ(run.exit_code, 1) << run.output;
  } else {
    EXPECT_EQ(run.end, refused ? ChildRun::End::Error : ChildRun::End::Returned)
        << end_name(run.end) << " (signal " << run.signal << "): " << run.output;
  }
  for (const std::string& e : c.expect) EXPECT_NE(run.output.find(e), std::string::npos) << "missing '" << e << "' in: " << run.output;
  EXPECT_LT(run.seconds, cli ? kCliTimeBoundS : kLibraryTimeBoundS);
  EXPECT_LT(above, kMemoryBoundMiB) << "peak " << run.peak_rss_kib << " KiB, baseline " << baseline_kib << " KiB";
}

}  // namespace

const std::string& scratch_dir() {
  static const std::string dir = [] {
    std::string tmpl = (std::filesystem::temp_directory_path() / "vtla_limits_XXXXXX").string();
    if (!::mkdtemp(tmpl.data())) throw std::runtime_error("mkdtemp failed");
    return tmpl;
  }();
  return dir;
}

long library_baseline_kib() {
  static const long kib = run_in_child([] {}, 60).peak_rss_kib;
  return kib;
}

long cli_baseline_kib() {
  static const long kib = [] {
    const std::string small = scratch_dir() + "/small.yaml";
    std::ofstream(small) << "a: 1\nb: [1, 2]\n";
    const ChildRun run = run_command({VTLA_CLI, "config", "resolve", small}, 120);
    EXPECT_EQ(run.exit_code, 0) << run.output;
    return run.peak_rss_kib;
  }();
  return kib;
}

void expect_refused(const HostileCase& c, const std::function<void()>& work) {
  const long baseline = library_baseline_kib();
  check(c, run_in_child(work, 4 * kLibraryTimeBoundS), false, baseline);
}

void expect_accepted(const HostileCase& c, const std::function<void()>& work) {
  const long baseline = library_baseline_kib();
  check(c, run_in_child(work, 4 * kLibraryTimeBoundS), false, baseline, false);
}

void expect_cli_refused(const HostileCase& c, const std::vector<std::string>& argv) {
  const long baseline = cli_baseline_kib();
  std::vector<std::string> full{VTLA_CLI};
  full.insert(full.end(), argv.begin(), argv.end());
  check(c, run_command(full, 2 * kCliTimeBoundS), true, baseline);
}

}  // namespace vtla::test
