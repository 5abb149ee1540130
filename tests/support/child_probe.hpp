#pragma once
// Runs a piece of work in a child process and measures it: wall time, the child's peak resident
// memory (wait4's ru_maxrss) and how it ended. A hostile input that hangs, crashes or exhausts
// memory then costs the child, never the test process, and the figures are the child's alone.
//
// run_in_child forks: call it before anything starts threads (LibTorch's pools start on first
// use), since only the calling thread exists in the child. run_command forks and execs a program.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <exception>
#include <functional>
#include <string>
#include <vector>

#include "vtla/core/error.hpp"

namespace vtla::test {

struct ChildRun {
  enum class End { Returned, Error, OtherException, Exited, Signal, TimedOut };
  End end = End::Returned;
  std::string output;  // the Error's message (run_in_child), or stdout + stderr (run_command)
  int exit_code = 0;   // run_command: the program's exit status
  int signal = 0;      // End::Signal: the signal that ended the child
  double seconds = 0;
  long peak_rss_kib = 0;  // ru_maxrss; a forked child starts with its parent's resident pages
};

inline const char* end_name(ChildRun::End e) {
  switch (e) {
    case ChildRun::End::Returned: return "returned";
    case ChildRun::End::Error: return "vtla::Error";
    case ChildRun::End::OtherException: return "another exception";
    case ChildRun::End::Exited: return "exited";
    case ChildRun::End::Signal: return "killed by a signal";
    case ChildRun::End::TimedOut: return "timed out";
  }
  return "?";
}

namespace detail {

// Reads `fd` to its end or until `timeout_s`; kills and reaps `pid` either way and fills `run`.
inline void collect(pid_t pid, int fd, double timeout_s, std::chrono::steady_clock::time_point start, ChildRun& run) {
  bool timed_out = false;
  char buf[4096];
  for (;;) {
    const double left = timeout_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (left <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left * 1000) + 1);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;
    const ssize_t n = ::read(fd, buf, sizeof(buf));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    if (run.output.size() < (1u << 20)) run.output.append(buf, static_cast<size_t>(n));
  }
  ::close(fd);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  rusage usage{};
  while (::wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  run.peak_rss_kib = usage.ru_maxrss;
  if (timed_out) {
    run.end = ChildRun::End::TimedOut;
  } else if (WIFSIGNALED(status)) {
    run.end = ChildRun::End::Signal;
    run.signal = WTERMSIG(status);
  } else {
    run.exit_code = WEXITSTATUS(status);
  }
}

}  // namespace detail

// Runs `work` in a forked child. End::Error with the message when it throws vtla::Error.
inline ChildRun run_in_child(const std::function<void()>& work, double timeout_s) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::close(fds[0]);
    int code = 0;
    std::string message;
    try {
      work();
    } catch (const vtla::Error& e) {
      code = 10;
      message = e.what();
    } catch (const std::exception& e) {
      code = 11;
      message = e.what();
    } catch (...) {
      code = 11;
      message = "a non-standard exception";
    }
    for (size_t off = 0; off < message.size();) {
      const ssize_t n = ::write(fds[1], message.data() + off, message.size() - off);
      if (n <= 0) break;
      off += static_cast<size_t>(n);
    }
    ::_exit(code);  // no destructors or atexit handlers of the parent's state
  }
  ::close(fds[1]);
  ChildRun run;
  detail::collect(pid, fds[0], timeout_s, start, run);
  if (run.end == ChildRun::End::Returned) {
    if (run.exit_code == 10) run.end = ChildRun::End::Error;
    else if (run.exit_code == 11) run.end = ChildRun::End::OtherException;
    else if (run.exit_code != 0) run.end = ChildRun::End::Exited;
  }
  return run;
}

// Runs `argv` (argv[0] a path) with stdout and stderr captured together.
inline ChildRun run_command(const std::vector<std::string>& argv, double timeout_s) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  if (pid == 0) {
    ::dup2(fds[1], 1);
    ::dup2(fds[1], 2);
    ::close(fds[0]);
    ::close(fds[1]);
    ::execv(args[0], args.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  ChildRun run;
  detail::collect(pid, fds[0], timeout_s, start, run);
  if (run.end == ChildRun::End::Returned) run.end = ChildRun::End::Exited;
  return run;
}

}  // namespace vtla::test
