#pragma once
// The trainer's side of data parallelism (docs/training.md, "Distributed training"): which part of
// each global batch this rank takes, what it alone may write, the seeds that differ per rank, and
// the collectives of a step (the global mean loss, gradient averaging in buckets, waiting while
// rank 0 validates or checkpoints). In a single process (world 1) every call is the identity or
// does nothing, so the training loop reads the same at any world size.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/policy/policy.hpp"
#include "vtla/train/dist_env.hpp"
#include "vtla/train/grad_buckets.hpp"
#include "vtla/train/process_group.hpp"

namespace vtla::train {

class DataParallel {
 public:
  explicit DataParallel(DistributedOptions options) : o_(std::move(options)) {}

  int rank() const noexcept { return o_.enabled() ? o_.rank : 0; }
  int world() const noexcept { return o_.enabled() ? o_.world : 1; }
  bool rank0() const noexcept { return rank() == 0; }

  // Every rank needs at least one training sample (checked with the data, before any step).
  void check_samples(size_t train_samples, const std::string& where) const;

  // Joins the group (after the local checks, so a bad input fails before any rank waits) and
  // gives every rank rank 0's initial weights and buffers.
  void connect(Policy& policy);
  // The same for any model: `state` holds the same tensors in the same order on every rank.
  void connect(const std::vector<torch::Tensor>& state);
  ProcessGroup* group() const noexcept { return group_.get(); }  // after connect(); null alone
  // Every rank resumes from the same step (they must see the same run directory).
  void check_same_step(int64_t step);

  // This rank's contiguous part of a global batch, and the position of its first sample there.
  std::vector<size_t> local(const std::vector<size_t>& global) const;
  int64_t local_offset(int64_t global_batch) const { return static_cast<int64_t>(rank()) * global_batch / world(); }
  // Noise and dropout seeds: rank 0 keeps the single-process seed, the others get their own stream.
  uint64_t rank_seed(uint64_t seed) const;

  // The mean over the ranks of a per-rank mean (equal slices: the global batch's mean).
  double mean(double local_value, int64_t step);
  // After backward: every gradient becomes its mean over the ranks (before clipping).
  void average_gradients(const std::vector<torch::Tensor>& params, int64_t step);
  // After a step where rank 0 alone validated or wrote a checkpoint: the others wait for it.
  void rank0_done(const std::string& what, int64_t step);

 private:
  DistributedOptions o_;
  std::unique_ptr<ProcessGroup> group_;
  std::unique_ptr<GradientBuckets> buckets_;
};

}  // namespace vtla::train
