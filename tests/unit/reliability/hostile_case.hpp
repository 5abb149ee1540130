#pragma once
// One hostile input, run in a forked child and measured (child_probe.hpp): it must be refused with
// a vtla::Error whose message names the limit, within a time bound and a memory bound above the
// baseline (the peak of a child that does nothing). Every case adds a row to the report that
// VTLA_LIMITS_REPORT=<file> writes as a Markdown table when the test ends.
#include <functional>
#include <string>
#include <vector>

#include "child_probe.hpp"

namespace vtla::test {

// Bounds for every case. Time is generous (a loaded 2-core machine; no tight timings asserted):
// a refusal takes milliseconds, the CLI rows include loading LibTorch.
constexpr double kLibraryTimeBoundS = 10;
constexpr double kCliTimeBoundS = 60;
#if defined(__SANITIZE_ADDRESS__)
constexpr double kMemoryBoundMiB = 768;  // AddressSanitizer's redzones and quarantine triple the heap
#else
constexpr double kMemoryBoundMiB = 256;  // peak resident memory above the baseline
#endif

struct HostileCase {
  std::string name;   // what the input is, e.g. "YAML alias bomb (9 levels, 342 bytes)"
  std::string limit;  // the limit that refuses it, e.g. "200,000 values per document"
  std::vector<std::string> expect;  // substrings of the refusal (the limit's number among them)
};

// Runs `work` in a child and checks the refusal; records the row.
void expect_refused(const HostileCase& c, const std::function<void()>& work);
// Runs `work` in a child that must return normally, within the same bounds (the largest input a
// limit still accepts); records the row.
void expect_accepted(const HostileCase& c, const std::function<void()>& work);
// The same for a `vtla` command line that must exit 1 with the refusal on stderr.
void expect_cli_refused(const HostileCase& c, const std::vector<std::string>& argv);

// Peak memory of a child that does nothing (library cases) and of `vtla` on a small valid
// config (CLI cases), in KiB, measured once.
long library_baseline_kib();
long cli_baseline_kib();

// The path of a fresh scratch directory for this test process.
const std::string& scratch_dir();

}  // namespace vtla::test
