// MuJoCo's error and warning hooks. By default mju_error prints and calls exit(): a library must
// not take the process down for a bad model, so errors become vtla::Error thrown from the MuJoCo
// call (MuJoCo is built with unwind tables, so the exception crosses its C frames), and warnings
// are recorded per thread for the Scene that was stepping to report.
#include <mujoco/mujoco.h>

#include <deque>
#include <mutex>
#include <string>

#include "vtla/core/error.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::sim {

namespace {

constexpr size_t kMaxWarnings = 100;
thread_local std::deque<std::string> t_warnings;

void on_error(const char* msg) { throw Error("MuJoCo", msg ? msg : "unknown error"); }

void on_warning(const char* msg) {
  if (t_warnings.size() >= kMaxWarnings) t_warnings.pop_front();
  t_warnings.emplace_back(msg ? msg : "unknown warning");
}

}  // namespace

void install_mujoco_handlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = on_error;
    mju_user_warning = on_warning;
  });
}

std::vector<std::string> take_mujoco_warnings() {
  std::vector<std::string> out(t_warnings.begin(), t_warnings.end());
  t_warnings.clear();
  return out;
}

}  // namespace vtla::sim
