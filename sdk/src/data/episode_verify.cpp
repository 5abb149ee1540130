// EpisodeReader::verify_in_child: a whole-file read in a forked child, so that a crash inside
// libhdf5 on a hostile file becomes an Error instead of ending the caller's process.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <exception>
#include <string>

#include "vtla/core/error.hpp"
#include "vtla/data/episodes.hpp"

namespace vtla {

namespace {

// In the child: read everything, report the outcome on `fd`, never return.
[[noreturn]] void child_read(const std::string& path, int fd) {
  int code = 0;
  std::string message;
  try {
    EpisodeReader reader(path);
    for (const std::string& demo : reader.demos()) reader.read(demo, true);
  } catch (const std::exception& e) {
    code = 3;
    message = e.what();
  } catch (...) {
    code = 4;
    message = path + ": reading it threw a non-standard exception";
  }
  for (size_t off = 0; off < message.size();) {
    const ssize_t n = ::write(fd, message.data() + off, message.size() - off);
    if (n <= 0) break;
    off += static_cast<size_t>(n);
  }
  ::_exit(code);
}

}  // namespace

void EpisodeReader::verify_in_child(const std::string& path, double timeout_s) {
  int fds[2];
  if (::pipe(fds) != 0) throw Error(path, std::string("cannot verify: pipe: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]), ::close(fds[1]);
    throw Error(path, std::string("cannot verify: fork: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child_read(path, fds[1]);
  }
  ::close(fds[1]);
  std::string message;
  bool timed_out = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::min<int64_t>(left.count(), 1000)));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) continue;
    char buf[4096];
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the child exited (or closed the pipe dying)
    if (message.size() < 64 * 1024) message.append(buf, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    throw Error(path, "refused: reading it took longer than " + std::to_string(static_cast<int>(timeout_s)) +
                          " s in the verification child (corrupt or hostile file?)");
  if (WIFSIGNALED(status))
    throw Error(path, std::string("refused: reading it crashed the verification child with signal ") +
                          std::to_string(WTERMSIG(status)) + " (" + ::strsignal(WTERMSIG(status)) +
                          ") inside libhdf5: a corrupt or hostile file");
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  // An exit without a message is a crash that something in the child caught (a sanitizer build
  // reports a SEGV and exits 1).
  if (message.empty())
    throw Error(path, "refused: the verification child ended with status " + std::to_string(WEXITSTATUS(status)) +
                          " without an error, a crash inside libhdf5: a corrupt or hostile file");
  throw Error(message);
}

}  // namespace vtla
