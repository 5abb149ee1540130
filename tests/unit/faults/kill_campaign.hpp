#pragma once
// A seeded SIGKILL campaign against one writer that claims to replace its target atomically.
//
// The test process forks a child per write: the child tells the parent (over a pipe) that it is
// about to write, performs one complete write of a numbered version and reports that it is done.
// The parent kills it after a seeded uniform delay within the measured duration of one write, so
// kills land early, late and everywhere between, then loads the target with the SDK's real loader
// and classifies it: the previous version intact, the new version complete, corrupted (the loader
// refused it, or it holds neither version, or a listing offered a partial one) or lost (absent).
// After the kills one unkilled write must succeed over whatever the killed writers left behind.
//
// The forks are taken from a process with exactly one thread (checked before each fork): LibTorch
// runs with 1 thread here and nothing else in the test starts threads in the parent.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace vtla::test {

struct WriterUnderTest {
  std::string name;    // the table's row, e.g. "Policy::save (directory)"
  std::string target;  // the file or folder the writer replaces
  // Runs in the child before it reports "writing": prepares version `v` (nothing is written yet).
  std::function<void(int64_t v)> prepare;
  // Runs in the child: writes version `v` over the target.
  std::function<void(int64_t v)> write;
  // Runs in the parent: loads the target with the SDK's loader and returns the version it holds,
  // nullopt when the target is absent; throws when the loader refuses it or the content is not one
  // whole version. Listing checks (a listing must never offer a partial copy) throw the same way.
  std::function<std::optional<int64_t>()> observe;
  // When set, runs in the parent after the kills, before the final write: what the program does
  // after a crash before it writes again (the trainer's remove_stale_temporaries).
  std::function<void()> recover;
  // When set, the target is removed before every write: the campaign kills first-time writes
  // (the "previous version" is then "absent", and an absent target counts as intact).
  bool fresh = false;
};

struct CampaignResult {
  std::string writer;
  int kills = 0;
  int in_flight = 0;  // kills that landed before the child reported the write done
  int old_intact = 0;
  int new_complete = 0;
  int corrupted = 0;
  int lost = 0;
  double write_ms = 0;           // median duration of one unkilled write
  int stale_most = 0;            // the most hidden temp entries beside the target after any kill
  int stale_after_next = 0;      // ... after the final unkilled write
  bool final_write_ok = false;   // the final write succeeded and loads as the new version
  std::vector<std::string> problems;  // one line per corrupted or lost outcome (first few)
};

// Writes version 0, measures a write, kills `kills` writes (seed `seed`), then writes once more.
CampaignResult run_kill_campaign(const WriterUnderTest& w, int kills, uint64_t seed);

// Every result so far, for the report (the Markdown table printed and written to
// $VTLA_FAULTS_REPORT when the test program ends).
void record(const CampaignResult& r);
std::string results_markdown();

// Temporaries beside `target`: entries of its folder whose names begin with '.' or hold ".tmp".
int hidden_entries_beside(const std::string& target);

}  // namespace vtla::test
