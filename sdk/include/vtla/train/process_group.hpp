#pragma once
// The ranks of a data-parallel job talking to each other (docs/training.md, "Distributed
// training"): LibTorch's c10d TCPStore (served by rank 0 at MASTER_ADDR:MASTER_PORT) for the
// rendezvous, and a Gloo process group over TCP for the collectives. c10d stays behind this
// class, so nothing that includes it needs Gloo's headers. Every collective is blocking and must
// be called by all ranks in the same order. A rank that dies or stalls makes the others' pending
// call fail with a vtla::Error naming the operation within `timeout_s`, not hang; a group whose
// call failed is not usable any more.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/export.hpp"
#include "vtla/train/dist_env.hpp"

namespace vtla::train {

class VTLA_API ProcessGroup {
 public:
  // Joins the job: waits up to options.timeout_s for all ranks to reach the store, then connects
  // Gloo's full mesh. The network device is the address this host uses towards MASTER_ADDR
  // (GLOO_SOCKET_IFNAME names an interface instead).
  explicit ProcessGroup(const DistributedOptions& options);
  ~ProcessGroup();
  ProcessGroup(const ProcessGroup&) = delete;
  ProcessGroup& operator=(const ProcessGroup&) = delete;

  int rank() const noexcept;
  int world() const noexcept;

  // In-place element-wise sum over the ranks of each tensor (dense, contiguous, CPU). `what`
  // names the operation in errors ("the gradient all-reduce of step 12"). The tensors are
  // reduced concurrently.
  void allreduce_sum(std::vector<torch::Tensor>& tensors, const std::string& what);
  double allreduce_sum(double value, const std::string& what);
  // Rank 0's tensors copied into every rank's (same shapes and dtypes on all ranks), bucketed.
  void broadcast_from_rank0(const std::vector<torch::Tensor>& tensors, const std::string& what);
  void barrier(const std::string& what);

  // Rank 0 alone did something slow (validation, a checkpoint): it calls this when done, the
  // others wait here up to options.rank0_io_timeout_s. `key` must be new for every call.
  void rank0_done(const std::string& key);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtla::train
