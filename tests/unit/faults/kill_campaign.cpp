#include "kill_campaign.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>
#include <thread>

#include <opencv2/core.hpp>

#include "vtla/policy/threading.hpp"

namespace vtla::test {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

int threads_of_this_process() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("Threads:", 0) == 0) return std::stoi(line.substr(8));
  return -1;
}

// One forked write. The child writes 'S' when it starts writing and 'D' when the write returned;
// 'E' and a message when it threw.
struct Child {
  pid_t pid = -1;
  int fd = -1;  // the pipe's read end
};

Child spawn(const WriterUnderTest& w, int64_t v) {
  const int threads = threads_of_this_process();
  if (threads != 1)
    throw std::runtime_error("refusing to fork a writer from a process with " + std::to_string(threads) +
                             " threads (a lock held by another thread would stay held in the child)");
  int p[2];
  if (::pipe(p) != 0) throw std::runtime_error("pipe failed");
  std::cout.flush(), std::cerr.flush();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    ::close(p[0]);
    auto say = [&](const std::string& s) { (void)!::write(p[1], s.data(), s.size()); };
    try {
      if (w.prepare) w.prepare(v);
      say("S");
      w.write(v);
      say("D");
    } catch (const std::exception& e) {
      say(std::string("E") + e.what());
    }
    ::_exit(0);  // no destructors or atexit handlers of the parent's state run in the child
  }
  ::close(p[1]);
  return {pid, p[0]};
}

// Reads until `c` arrives (or the child closes the pipe); returns everything read.
std::string read_until(int fd, char c) {
  std::string got;
  char buf[512];
  while (got.find(c) == std::string::npos && got.find('E') == std::string::npos) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n <= 0) break;
    got.append(buf, static_cast<size_t>(n));
  }
  return got;
}

std::string finish(Child& c) {
  std::string rest;
  char buf[512];
  for (ssize_t n; (n = ::read(c.fd, buf, sizeof buf)) > 0;) rest.append(buf, static_cast<size_t>(n));
  ::close(c.fd);
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  return rest;
}

// An unkilled write in a child; returns its duration in milliseconds, throws what the child threw.
double complete_write(const WriterUnderTest& w, int64_t v) {
  Child c = spawn(w, v);
  std::string got = read_until(c.fd, 'S');
  const auto t0 = Clock::now();
  got += read_until(c.fd, 'D');
  const double ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
  got += finish(c);
  if (const size_t e = got.find('E'); e != std::string::npos)
    throw std::runtime_error(w.name + ": writing version " + std::to_string(v) + " failed: " + got.substr(e + 1));
  if (got.find('D') == std::string::npos) throw std::runtime_error(w.name + ": the writer died writing version " + std::to_string(v));
  return ms;
}

void remove_target(const std::string& target) {
  std::error_code ec;
  fs::remove_all(target, ec);
}

}  // namespace

int hidden_entries_beside(const std::string& target) {
  const fs::path dir = fs::path(target).parent_path();
  int n = 0;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    n += name.rfind('.', 0) == 0 || name.find(".tmp") != std::string::npos;
  }
  return n;
}

CampaignResult run_kill_campaign(const WriterUnderTest& w, int kills, uint64_t seed) {
  CampaignResult r;
  r.writer = w.name;
  // Version 0 in place, then three unkilled writes to measure one write.
  if (w.fresh) remove_target(w.target);
  complete_write(w, 0);
  std::vector<double> ms;
  int64_t current = 0;
  for (int i = 0; i < 3; ++i) {
    if (w.fresh) remove_target(w.target);
    ms.push_back(complete_write(w, ++current));
  }
  std::sort(ms.begin(), ms.end());
  r.write_ms = ms[1];
  if (w.observe() != current) throw std::runtime_error(w.name + ": an unkilled write does not load back as its version");

  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> delay_ms(0.0, r.write_ms);
  auto problem = [&](const std::string& s) {
    if (r.problems.size() < 8) r.problems.push_back(s);
  };
  for (int k = 0; k < kills; ++k) {
    if (w.fresh) remove_target(w.target);
    const std::optional<int64_t> before = w.fresh ? std::nullopt : std::optional<int64_t>(current);
    const int64_t next = current + 1;
    const double delay = delay_ms(rng);
    Child c = spawn(w, next);
    std::string got = read_until(c.fd, 'S');
    if (got.find('S') == std::string::npos) {
      got += finish(c);
      throw std::runtime_error(w.name + ": kill " + std::to_string(k) + ": the writer did not start: " + got);
    }
    std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(delay));
    ::kill(c.pid, SIGKILL);
    got += finish(c);
    if (const size_t e = got.find('E'); e != std::string::npos)
      throw std::runtime_error(w.name + ": kill " + std::to_string(k) + ": the writer failed by itself: " + got.substr(e + 1));
    ++r.kills;
    r.in_flight += got.find('D') == std::string::npos;
    const std::string at = "kill " + std::to_string(k) + " (" + std::to_string(delay) + " ms into the write)";
    r.stale_most = std::max(r.stale_most, hidden_entries_beside(w.target));
    bool defined = true;
    try {
      const std::optional<int64_t> seen = w.observe();
      if (seen == before) {
        ++r.old_intact;
      } else if (seen == next) {
        ++r.new_complete;
        current = next;
      } else if (!seen) {
        ++r.lost, defined = false;
        problem(at + ": the target is gone");
      } else {
        ++r.corrupted, defined = false;
        problem(at + ": the target holds version " + std::to_string(*seen) + ", expected " +
                (before ? std::to_string(*before) : std::string("none")) + " or " + std::to_string(next));
      }
    } catch (const std::exception& e) {
      ++r.corrupted, defined = false;
      problem(at + ": " + e.what());
    }
    if (!defined) {
      // Put one good version back so that the next kill starts from something defined.
      current = next + 1;
      if (w.fresh) remove_target(w.target);
      complete_write(w, current);
    }
  }
  // What the killed writers left must not block the next write.
  if (w.recover) w.recover();
  if (w.fresh) remove_target(w.target);
  try {
    complete_write(w, current + 1);
    r.final_write_ok = w.observe() == current + 1;
  } catch (const std::exception& e) {
    problem(std::string("the write after the kills: ") + e.what());
  }
  r.stale_after_next = hidden_entries_beside(w.target);
  return r;
}

namespace {

std::vector<CampaignResult>& results() {
  static std::vector<CampaignResult> all;
  return all;
}

// One thread everywhere before any test runs (the campaigns fork this process): LibTorch and
// OpenBLAS (vtla::set_threads) and OpenCV, whose TBB workers would otherwise outlive a cvtColor.
// Prints the table and writes it to $VTLA_FAULTS_REPORT when the test program ends.
class ReportWriter : public testing::Environment {
 public:
  void SetUp() override {
    vtla::set_threads(1);
    cv::setNumThreads(1);
  }
  void TearDown() override {
    if (results().empty()) return;
    const std::string md = results_markdown();
    std::cout << "\n" << md;
    if (const char* path = std::getenv("VTLA_FAULTS_REPORT"); path && *path) {
      std::ofstream out(path);
      out << md;
      if (!out) std::cerr << "cannot write the fault-injection report to " << path << "\n";
    }
  }
};
[[maybe_unused]] testing::Environment* const kReport = testing::AddGlobalTestEnvironment(new ReportWriter);

}  // namespace

void record(const CampaignResult& r) {
  results().push_back(r);
  for (const std::string& p : r.problems) std::cout << r.writer << ": " << p << "\n";
}

std::string results_markdown() {
  std::ostringstream o;
  o << "| writer | kills | inside the write | old intact | new complete | corrupted | lost | one write [ms] | "
       "stale temps: most after a kill / after the next write | next write |\n"
    << "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const CampaignResult& r : results()) {
    char ms[32];
    std::snprintf(ms, sizeof ms, "%.1f", r.write_ms);
    o << "| " << r.writer << " | " << r.kills << " | " << r.in_flight << " | " << r.old_intact << " | " << r.new_complete
      << " | " << r.corrupted << " | " << r.lost << " | " << ms << " | " << r.stale_most << " / "
      << r.stale_after_next << " | " << (r.final_write_ok ? "ok" : "FAILED") << " |\n";
  }
  return o.str();
}

}  // namespace vtla::test
