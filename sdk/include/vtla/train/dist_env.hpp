#pragma once
// Where a training process sits in a data-parallel job (docs/training.md, "Distributed training"):
// its rank, the world size and the rendezvous address, as torchrun's environment gives them
// (MASTER_ADDR, MASTER_PORT, RANK, WORLD_SIZE, LOCAL_RANK). `vtla train --nproc N` sets the same
// variables for the ranks it starts, so a local job and a multi-machine one join the same way.
// No LibTorch here.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "vtla/export.hpp"

namespace vtla::train {

struct VTLA_API DistributedOptions {
  int rank = 0, world = 1;  // world 1: a single process, nothing below is used
  int local_rank = 0;       // the rank on this machine (LOCAL_RANK)
  std::string master_addr;  // rank 0's host: it serves the rendezvous store
  int master_port = 0;
  // torchrun's static rendezvous serves the store from its agent (TORCHELASTIC_USE_AGENT_STORE=True):
  // then every rank is a client, under the key prefix of the agent's restart attempt.
  bool agent_store = false;
  int restart_count = 0;    // TORCHELASTIC_RESTART_COUNT
  double timeout_s = 60;    // a collective (gradient all-reduce, rendezvous) that waits longer fails
  // How long the other ranks wait while rank 0 alone validates or writes a checkpoint; a rank 0
  // that dies meanwhile is noticed at once (its store closes), this bounds only a stalled one.
  double rank0_io_timeout_s = 1800;
  double bucket_mb = 25;    // gradients are all-reduced in flat buckets of at most this size

  bool enabled() const noexcept { return world > 1; }
};

// Reads torchrun's variables through `getenv` (default: the process environment). Without
// WORLD_SIZE, or with WORLD_SIZE=1, the process trains alone. With WORLD_SIZE > 1 it is a rank:
// RANK, MASTER_ADDR and MASTER_PORT must be set, RANK in [0, WORLD_SIZE), LOCAL_RANK (default
// RANK) in [0, LOCAL_WORLD_SIZE) when that is given. Errors name the variable and its value.
// TORCHELASTIC_USE_AGENT_STORE and TORCHELASTIC_RESTART_COUNT are read as torch.distributed does.
using GetEnv = std::function<std::optional<std::string>(const std::string& name)>;
VTLA_API DistributedOptions distributed_from_environment(const GetEnv& getenv = {});

}  // namespace vtla::train
