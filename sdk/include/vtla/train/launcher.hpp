#pragma once
// The local launcher behind `vtla train --nproc N` (docs/training.md, "Distributed training"):
// starts N copies of a command as the ranks of one job on this machine, each with torchrun's
// variables (MASTER_ADDR=127.0.0.1, MASTER_PORT a free port, RANK, WORLD_SIZE, LOCAL_RANK,
// LOCAL_WORLD_SIZE), and watches them. When a rank exits non-zero or is killed, the others get
// `grace_s` to finish on their own (they usually fail at once with their own error), then SIGTERM,
// then SIGKILL, and launch_local throws an Error naming the first rank that failed and its exit
// status or signal. The ranks die with the launcher (PR_SET_PDEATHSIG).
//
// The ranks' stderr passes through the launcher: rank 0's as it comes (progress bars included),
// other ranks' lines prefixed "[rank k] ". An error line ("vtla: error: ...") is printed once
// however many ranks print it, so bad input shows one error, not one per rank.
#include <functional>
#include <string>
#include <sys/types.h>
#include <vector>

#include "vtla/export.hpp"

namespace vtla::train {

struct VTLA_API LaunchOptions {
  int nproc = 2;
  int master_port = 0;    // 0: a free port on 127.0.0.1
  double grace_s = 5;     // after a failure, how long the other ranks may take to exit by themselves
  std::string where = "--nproc";  // the error's context ("vtla train --nproc 2")
  std::function<void(int rank, pid_t pid)> on_start;  // called once per started rank (tests)
};

// Runs argv (argv[0]: the executable's path) as options.nproc ranks and waits for all of them.
// Returns when every rank exited with status 0.
VTLA_API void launch_local(const std::vector<std::string>& argv, const LaunchOptions& options);

// A TCP port on 127.0.0.1 that nothing listened on a moment ago.
VTLA_API int free_local_port();

}  // namespace vtla::train
