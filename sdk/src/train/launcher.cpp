// Local ranks: fork/exec with torchrun's variables, stderr forwarding, the watchdog (launcher.hpp).
#include "vtla/train/launcher.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <set>

#include "vtla/core/error.hpp"

extern char** environ;

namespace vtla::train {

namespace {

using Clock = std::chrono::steady_clock;

const std::string kErr = "vtla: error: ";
const char* kTorchrunVars[] = {"MASTER_ADDR", "MASTER_PORT", "RANK", "WORLD_SIZE", "LOCAL_RANK", "LOCAL_WORLD_SIZE",
                               "GROUP_RANK", "ROLE_RANK", "ROLE_WORLD_SIZE", "VTLA_PROGRESS_TTY"};

volatile sig_atomic_t g_signal = 0;
void on_signal(int s) { g_signal = s; }

void write_all(int fd, const std::string& s) {
  size_t done = 0;
  while (done < s.size()) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    done += static_cast<size_t>(n);
  }
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const int s = WTERMSIG(status);
    const char* abbrev = sigabbrev_np(s);
    return "was killed by signal " + std::to_string(s) + (abbrev ? std::string(" (SIG") + abbrev + ")" : std::string());
  }
  return "ended with wait status " + std::to_string(status);
}

// The ranks' stderr, forwarded to ours: rank 0's bytes as they come, the others' whole lines
// tagged with their rank, each distinct error line once.
class Forwarder {
 public:
  explicit Forwarder(int ranks) : pending_(static_cast<size_t>(ranks)) {}

  void feed(int rank, const char* data, size_t n) {
    std::string& buf = pending_[static_cast<size_t>(rank)];
    buf.append(data, n);
    for (size_t nl; (nl = buf.find('\n')) != std::string::npos;) {
      line(rank, buf.substr(0, nl + 1));
      buf.erase(0, nl + 1);
    }
    if (rank == 0 && !buf.empty()) {  // a progress bar redraws without a newline: pass it on now
      const size_t hold = error_start(buf);
      write_all(STDERR_FILENO, buf.substr(0, hold));
      buf.erase(0, hold);
    }
  }

  void finish(int rank) {
    std::string& buf = pending_[static_cast<size_t>(rank)];
    if (!buf.empty()) line(rank, buf + "\n");
    buf.clear();
  }

 private:
  // Where an error line may begin in a partial line: its "vtla: error: " or a prefix of it at the end.
  static size_t error_start(const std::string& s) {
    const size_t at = s.find(kErr);
    if (at != std::string::npos) return at;
    for (size_t k = std::min(s.size(), kErr.size() - 1); k > 0; --k)
      if (s.compare(s.size() - k, k, kErr, 0, k) == 0) return s.size() - k;
    return s.size();
  }

  void line(int rank, const std::string& l) {
    const size_t at = l.find(kErr);
    if (at == std::string::npos) {
      write_all(STDERR_FILENO, rank == 0 ? l : "[rank " + std::to_string(rank) + "] " + l);
      return;
    }
    if (at > 0) write_all(STDERR_FILENO, l.substr(0, at) + (rank == 0 ? "" : "\n"));
    const std::string message = l.substr(at + kErr.size());
    if (seen_.insert(message).second)
      write_all(STDERR_FILENO, kErr + (rank == 0 ? "" : "rank " + std::to_string(rank) + ": ") + message);
  }

  std::vector<std::string> pending_;
  std::set<std::string> seen_;
};

struct Rank {
  pid_t pid = -1;
  int err_fd = -1;     // read end of its stderr pipe; -1 once at EOF
  bool alive = false;
  bool stopped_by_us = false;
  int status = 0;
};

// NAME=VALUE strings for a rank: ours without any torchrun variable, then the rank's.
std::vector<std::string> rank_environment(int rank, int world, int port, bool progress_tty) {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string kv(*e);
    const std::string name = kv.substr(0, kv.find('='));
    bool drop = false;
    for (const char* v : kTorchrunVars) drop = drop || name == v;
    if (!drop) env.push_back(kv);
  }
  env.push_back("MASTER_ADDR=127.0.0.1");
  env.push_back("MASTER_PORT=" + std::to_string(port));
  env.push_back("RANK=" + std::to_string(rank));
  env.push_back("WORLD_SIZE=" + std::to_string(world));
  env.push_back("LOCAL_RANK=" + std::to_string(rank));
  env.push_back("LOCAL_WORLD_SIZE=" + std::to_string(world));
  if (rank == 0 && progress_tty) env.push_back("VTLA_PROGRESS_TTY=1");  // its stderr is our pipe, ours a terminal
  return env;
}

std::vector<char*> c_strings(std::vector<std::string>& v) {
  std::vector<char*> out;
  for (std::string& s : v) out.push_back(s.data());
  out.push_back(nullptr);
  return out;
}

// Installs SIGINT / SIGTERM handlers for the launcher's lifetime, restoring the old ones after.
class SignalScope {
 public:
  SignalScope() {
    g_signal = 0;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    ::sigaction(SIGINT, &sa, &old_int_);
    ::sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalScope() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace

int free_local_port() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw Error("--nproc", std::string("cannot open a socket to find a free port: ") + std::strerror(errno));
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  a.sin_port = 0;
  socklen_t len = sizeof a;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 || ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len) != 0) {
    const std::string why = std::strerror(errno);
    ::close(fd);
    throw Error("--nproc", "cannot find a free port on 127.0.0.1: " + why);
  }
  ::close(fd);
  return ntohs(a.sin_port);
}

void launch_local(const std::vector<std::string>& argv, const LaunchOptions& o) {
  if (argv.empty()) throw Error(o.where, "no command to launch");
  if (o.nproc < 1) throw Error(o.where, "the number of ranks must be >= 1 (got " + std::to_string(o.nproc) + ")");
  const int port = o.master_port > 0 ? o.master_port : free_local_port();
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  SignalScope signals;

  std::vector<Rank> ranks(static_cast<size_t>(o.nproc));
  auto stop_all = [&](int sig) {
    for (Rank& r : ranks)
      if (r.alive) {
        ::kill(r.pid, sig);
        r.stopped_by_us = true;
      }
  };
  const pid_t parent = ::getpid();
  for (int k = 0; k < o.nproc; ++k) {
    // Everything the child needs is built before fork: only async-signal-safe calls after it.
    std::vector<std::string> args = argv, env = rank_environment(k, o.nproc, port, tty);
    std::vector<char*> cargs = c_strings(args), cenv = c_strings(env);
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
      stop_all(SIGKILL);
      throw Error(o.where, std::string("cannot create a pipe for rank ") + std::to_string(k) + ": " + std::strerror(errno));
    }
    const pid_t pid = ::fork();
    if (pid < 0) {
      ::close(fds[0]);
      ::close(fds[1]);
      stop_all(SIGKILL);
      for (Rank& r : ranks)
        if (r.alive) ::waitpid(r.pid, nullptr, 0);
      throw Error(o.where, "cannot start rank " + std::to_string(k) + ": fork failed: " + std::strerror(errno));
    }
    if (pid == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);  // the ranks die with the launcher
      if (::getppid() != parent) ::_exit(127);
      ::dup2(fds[1], STDERR_FILENO);
      ::execve(cargs[0], cargs.data(), cenv.data());
      const char msg[] = "vtla: error: --nproc: cannot execute the rank's command\n";
      (void)!::write(STDERR_FILENO, msg, sizeof msg - 1);
      ::_exit(127);
    }
    ::close(fds[1]);
    ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
    Rank& r = ranks[static_cast<size_t>(k)];
    r.pid = pid, r.err_fd = fds[0], r.alive = true;
    if (o.on_start) o.on_start(k, pid);
  }

  Forwarder forward(o.nproc);
  char buf[8192];
  auto drain = [&](size_t k) {
    Rank& r = ranks[k];
    for (;;) {
      const ssize_t n = ::read(r.err_fd, buf, sizeof buf);
      if (n > 0) {
        forward.feed(static_cast<int>(k), buf, static_cast<size_t>(n));
        continue;
      }
      if (n == 0 || (errno != EINTR && errno != EAGAIN)) {  // EOF (or a broken pipe)
        forward.finish(static_cast<int>(k));
        ::close(r.err_fd);
        r.err_fd = -1;
      }
      if (n < 0 && errno == EINTR) continue;
      return;
    }
  };

  int first_failed = -1, interrupted = 0;
  std::vector<int> exit_order;
  Clock::time_point term_at{}, kill_at{};
  bool termed = false, killed = false;
  size_t alive = ranks.size();
  while (alive > 0) {
    std::vector<pollfd> fds;
    std::vector<size_t> which;
    for (size_t k = 0; k < ranks.size(); ++k)
      if (ranks[k].err_fd >= 0) {
        fds.push_back({ranks[k].err_fd, POLLIN, 0});
        which.push_back(k);
      }
    if (!fds.empty()) ::poll(fds.data(), fds.size(), 100);
    else ::usleep(100 * 1000);
    for (size_t i = 0; i < fds.size(); ++i)
      if (fds[i].revents) drain(which[i]);

    for (size_t k = 0; k < ranks.size(); ++k) {
      Rank& r = ranks[k];
      if (!r.alive) continue;
      int status = 0;
      const pid_t got = ::waitpid(r.pid, &status, WNOHANG);
      if (got != r.pid) continue;
      r.alive = false, r.status = status;
      --alive;
      exit_order.push_back(static_cast<int>(k));
      const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
      if (!ok && first_failed < 0 && !r.stopped_by_us) {
        first_failed = static_cast<int>(k);
        term_at = Clock::now() + std::chrono::milliseconds(static_cast<int64_t>(o.grace_s * 1000));
      }
    }
    if (g_signal && !interrupted) {
      interrupted = g_signal;
      stop_all(SIGTERM);
      termed = true;
      kill_at = Clock::now() + std::chrono::seconds(5);
    }
    const auto now = Clock::now();
    if (first_failed >= 0 && !termed && now >= term_at && alive > 0) {
      stop_all(SIGTERM);
      termed = true;
      kill_at = now + std::chrono::seconds(5);
    }
    if (termed && !killed && now >= kill_at && alive > 0) {
      stop_all(SIGKILL);
      killed = true;
    }
  }
  // What the ranks wrote before they exited; a descendant still holding a pipe is not waited for.
  for (size_t k = 0; k < ranks.size(); ++k)
    if (ranks[k].err_fd >= 0) {
      drain(k);
      if (ranks[k].err_fd >= 0) {
        forward.finish(static_cast<int>(k));
        ::close(ranks[k].err_fd);
      }
    }

  auto name = [&](int k) {
    return "rank " + std::to_string(k) + " (pid " + std::to_string(ranks[static_cast<size_t>(k)].pid) + ")";
  };
  if (interrupted)
    throw Error(o.where, "interrupted by signal " + std::to_string(interrupted) + ": the " + std::to_string(o.nproc) +
                             " ranks were stopped");
  if (first_failed < 0) return;
  std::string msg = name(first_failed) + " " + describe(ranks[static_cast<size_t>(first_failed)].status);
  std::vector<std::string> after;
  std::vector<int> stopped;
  for (int k : exit_order) {
    const Rank& r = ranks[static_cast<size_t>(k)];
    if (k == first_failed || (WIFEXITED(r.status) && WEXITSTATUS(r.status) == 0)) continue;
    if (r.stopped_by_us) stopped.push_back(k);
    else after.push_back("rank " + std::to_string(k) + " " + describe(r.status));
  }
  for (size_t i = 0; i < after.size(); ++i) msg += (i ? ", " : "; then ") + after[i];
  if (!stopped.empty()) {
    std::sort(stopped.begin(), stopped.end());
    std::string list;
    for (size_t i = 0; i < stopped.size(); ++i) list += (i ? ", " : "") + std::to_string(stopped[i]);
    msg += "; stopped rank" + std::string(stopped.size() > 1 ? "s " : " ") + list;
  }
  throw Error(o.where, msg);
}

}  // namespace vtla::train
