#pragma once
// A one-line progress bar on stderr (rate and ETA), shared by the datagen and rollout commands.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

namespace vtla::cli {

// A one-line progress bar on stderr: redrawn in place on a terminal, one line per tenth otherwise.
// VTLA_PROGRESS_TTY=1 counts as a terminal: `vtla train --nproc` sets it for rank 0, whose stderr
// it forwards to its own terminal.
class ProgressBar {
 public:
  explicit ProgressBar(std::string unit)
      : unit_(std::move(unit)), tty_(isatty(STDERR_FILENO) != 0 || forced_tty()), t0_(clock::now()) {}
  void update(size_t done, size_t total, const std::string& what) {
    const double s = std::chrono::duration<double>(clock::now() - t0_).count();
    const bool last = done >= total;
    if (!tty_ && !last && done * 10 / std::max<size_t>(total, 1) == shown_) return;
    shown_ = done * 10 / std::max<size_t>(total, 1);
    const double rate = s > 0 ? static_cast<double>(done) / s : 0.0;
    const double eta = rate > 0 ? static_cast<double>(total - done) / rate : 0.0;
    const int width = 30, fill = total ? static_cast<int>(width * done / total) : width;
    std::string bar(static_cast<size_t>(fill), '=');
    bar.resize(width, ' ');
    char line[256];
    std::snprintf(line, sizeof line, "[%s] %zu/%zu %s  %.2f %s/s  ETA %d:%02d  %s", bar.c_str(), done, total, unit_.c_str(),
                  rate, unit_.c_str(), static_cast<int>(eta) / 60, static_cast<int>(eta) % 60, what.c_str());
    std::cerr << (tty_ ? "\r\033[K" : "") << line << (tty_ && !last ? "" : "\n") << std::flush;
  }

 private:
  static bool forced_tty() {
    const char* v = std::getenv("VTLA_PROGRESS_TTY");
    return v && std::string(v) == "1";
  }
  using clock = std::chrono::steady_clock;
  std::string unit_;
  bool tty_;
  clock::time_point t0_;
  size_t shown_ = 0;
};

}  // namespace vtla::cli
