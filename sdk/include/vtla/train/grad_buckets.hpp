#pragma once
// Gradient averaging over the ranks of a data-parallel job (docs/training.md, "Distributed
// training"). LibTorch 1.13 has no C++ DistributedDataParallel, so the trainer does what DDP's
// reducer does, after backward and before clipping: the parameters' gradients are packed into
// flat buckets (consecutive parameters of one dtype, at most `cap_mb` each; a larger parameter
// gets a bucket of its own), each bucket is summed over the ranks in one all-reduce, divided by
// the world size and copied back. Every rank then holds the global batch's gradient, so clipping
// and the optimiser step agree bit for bit across ranks. A gradient that is undefined on a rank
// counts as zero; it stays undefined only where it is undefined on every rank.
#include <cstdint>
#include <string>
#include <vector>

#include <torch/types.h>

#include "vtla/export.hpp"
#include "vtla/train/process_group.hpp"

namespace vtla::train {

class VTLA_API GradientBuckets {
 public:
  GradientBuckets(std::vector<torch::Tensor> params, double cap_mb);

  // Replaces every parameter's gradient by its mean over the ranks of `group`.
  void average(ProcessGroup& group, const std::string& what);

  size_t buckets() const noexcept { return buckets_.size(); }

 private:
  struct Bucket {
    std::vector<size_t> params;  // indices into params_
    std::vector<int64_t> offsets;
    int64_t numel = 0;           // gradient elements; one "defined" flag per parameter follows them
    torch::Tensor flat;
  };
  std::vector<torch::Tensor> params_;
  std::vector<Bucket> buckets_;
};

}  // namespace vtla::train
