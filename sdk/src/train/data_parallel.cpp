// The trainer's data-parallel steps (data_parallel.hpp).
#include "train/data_parallel.hpp"
#include "train/seed_mix.hpp"

#include "vtla/core/error.hpp"
#include "vtla/train/batch_sampler.hpp"

namespace vtla::train {

void DataParallel::check_samples(size_t train_samples, const std::string& where) const {
  if (train_samples < static_cast<size_t>(world()))
    throw Error(where, "the training split has " + std::to_string(train_samples) + " samples, fewer than the " +
                           std::to_string(world()) + " ranks (more demonstrations, or fewer ranks)");
}

void DataParallel::connect(Policy& policy) {
  if (!o_.enabled()) return;
  std::vector<torch::Tensor> state;
  for (const auto& [name, t] : policy.state_dict()) state.push_back(t);  // sorted by name: the same order on every rank
  connect(state);
}

void DataParallel::connect(const std::vector<torch::Tensor>& state) {
  if (!o_.enabled()) return;
  group_ = std::make_unique<ProcessGroup>(o_);
  group_->broadcast_from_rank0(state, "the broadcast of rank 0's initial weights");
}

void DataParallel::check_same_step(int64_t step) {
  if (!group_) return;
  // Rank 0's step on every rank, then how many ranks differ from it: all ranks reach one verdict.
  const double mine = static_cast<double>(step);
  const int64_t step0 = static_cast<int64_t>(group_->allreduce_sum(rank0() ? mine : 0.0, "the resume step check"));
  const int64_t differing = static_cast<int64_t>(group_->allreduce_sum(step0 != step ? 1.0 : 0.0, "the resume step check"));
  if (differing == 0) return;
  const std::string fix = ": every rank must read the same run directory (--out on a shared file system)";
  if (step0 != step)
    throw Error("distributed training", "rank " + std::to_string(rank()) + " resumes from step " + std::to_string(step) +
                                            ", rank 0 from step " + std::to_string(step0) + fix);
  throw Error("distributed training", std::to_string(differing) + " rank(s) resume from another step than rank 0's " +
                                          std::to_string(step0) + fix);
}

std::vector<size_t> DataParallel::local(const std::vector<size_t>& global) const {
  return world() == 1 ? global : BatchSampler::slice(global, rank(), world());
}

uint64_t DataParallel::rank_seed(uint64_t seed) const {
  if (rank() == 0) return seed;
  return detail::splitmix64(seed + 0x9E3779B97F4A7C15ull * static_cast<uint64_t>(rank()));
}

double DataParallel::mean(double local_value, int64_t step) {
  if (!group_) return local_value;
  return group_->allreduce_sum(local_value, "the loss all-reduce of step " + std::to_string(step)) / world();
}

void DataParallel::average_gradients(const std::vector<torch::Tensor>& params, int64_t step) {
  if (!group_) return;
  if (!buckets_) buckets_ = std::make_unique<GradientBuckets>(params, o_.bucket_mb);
  buckets_->average(*group_, "the gradient all-reduce of step " + std::to_string(step));
}

void DataParallel::rank0_done(const std::string& what, int64_t step) {
  if (group_) group_->rank0_done(what + " at step " + std::to_string(step));
}

}  // namespace vtla::train
