// Bucketed gradient all-reduce (grad_buckets.hpp).
#include "vtla/train/grad_buckets.hpp"

#include <ATen/ATen.h>

#include "vtla/core/error.hpp"

namespace vtla::train {

GradientBuckets::GradientBuckets(std::vector<torch::Tensor> params, double cap_mb) : params_(std::move(params)) {
  const int64_t cap = std::max<int64_t>(1, static_cast<int64_t>(cap_mb * 1024 * 1024));
  int64_t bytes = 0;
  for (size_t i = 0; i < params_.size(); ++i) {
    const torch::Tensor& p = params_[i];
    const int64_t b = p.numel() * static_cast<int64_t>(p.element_size());
    const bool fits = !buckets_.empty() && bytes + b <= cap &&
                      params_[buckets_.back().params.front()].scalar_type() == p.scalar_type();
    if (!fits) {
      buckets_.emplace_back();
      bytes = 0;
    }
    Bucket& k = buckets_.back();
    k.params.push_back(i);
    k.offsets.push_back(k.numel);
    k.numel += p.numel();
    bytes += b;
  }
  for (Bucket& k : buckets_) {
    const torch::Tensor& first = params_[k.params.front()];
    k.flat = at::zeros({k.numel + static_cast<int64_t>(k.params.size())}, first.options().requires_grad(false));
  }
}

void GradientBuckets::average(ProcessGroup& group, const std::string& what) {
  at::NoGradGuard no_grad;
  std::vector<torch::Tensor> flats;
  for (Bucket& k : buckets_) {
    std::vector<double> defined(k.params.size(), 0.0);
    for (size_t j = 0; j < k.params.size(); ++j) {
      const torch::Tensor& g = params_[k.params[j]].grad();
      torch::Tensor slot = k.flat.slice(0, k.offsets[j], k.offsets[j] + params_[k.params[j]].numel());
      if (g.defined()) {
        if (g.is_sparse()) throw Error("distributed training", what + ": sparse gradients are not supported");
        slot.copy_(g.reshape({-1}));
        defined[j] = 1;
      } else {
        slot.zero_();
      }
    }
    k.flat.slice(0, k.numel).copy_(at::tensor(defined, at::kDouble));
    flats.push_back(k.flat);
  }
  group.allreduce_sum(flats, what);  // all buckets in flight together
  const double world = static_cast<double>(group.world());
  for (Bucket& k : buckets_) {
    k.flat.slice(0, 0, k.numel).div_(world);
    const torch::Tensor defined = k.flat.slice(0, k.numel).to(at::kDouble).contiguous();
    const double* ranks_with_grad = defined.data_ptr<double>();
    for (size_t j = 0; j < k.params.size(); ++j) {
      if (ranks_with_grad[j] == 0) continue;  // no rank has a gradient: it stays undefined
      torch::Tensor& p = params_[k.params[j]];
      torch::Tensor mean = k.flat.slice(0, k.offsets[j], k.offsets[j] + p.numel()).view(p.sizes());
      if (p.grad().defined()) p.mutable_grad().copy_(mean);
      else p.mutable_grad() = mean.clone();
    }
  }
}

}  // namespace vtla::train
