// Per-(seed, epoch) permutations cut into batches (batch_sampler.hpp).
#include "vtla/train/batch_sampler.hpp"

#include <numeric>
#include <random>
#include <string>

#include "vtla/core/error.hpp"
#include "train/seed_mix.hpp"

namespace vtla::train {

BatchSampler::BatchSampler(size_t samples, int64_t batch, uint64_t seed) : samples_(samples), batch_(batch), seed_(seed) {
  if (batch < 1) throw Error("batch sampler", "batch must be >= 1");
  if (samples < static_cast<size_t>(batch))
    throw Error("batch sampler", "the training data has " + std::to_string(samples) + " samples, fewer than one batch of " +
                                     std::to_string(batch));
  shuffle();
}

int64_t BatchSampler::batches_per_epoch() const noexcept { return static_cast<int64_t>(samples_) / batch_; }

void BatchSampler::shuffle() {
  order_.resize(samples_);
  std::iota(order_.begin(), order_.end(), size_t{0});
  // splitmix64 of (seed, epoch): an epoch's order depends on nothing else.
  std::mt19937_64 rng(detail::splitmix64(seed_ + 0x9E3779B97F4A7C15ull * static_cast<uint64_t>(pos_.epoch + 1)));
  for (size_t i = samples_ - 1; i > 0; --i) std::swap(order_[i], order_[std::uniform_int_distribution<size_t>(0, i)(rng)]);
}

std::vector<size_t> BatchSampler::next() {
  if (pos_.batch >= batches_per_epoch()) {
    ++pos_.epoch;
    pos_.batch = 0;
    shuffle();
  }
  const size_t start = static_cast<size_t>(pos_.batch * batch_);
  ++pos_.batch;
  return {order_.begin() + static_cast<std::ptrdiff_t>(start), order_.begin() + static_cast<std::ptrdiff_t>(start + batch_)};
}

void BatchSampler::seek(Position p) {
  if (p.epoch < 0 || p.batch < 0 || p.batch > batches_per_epoch())
    throw Error("batch sampler", "cannot resume at epoch " + std::to_string(p.epoch) + ", batch " + std::to_string(p.batch) +
                                     " (an epoch has " + std::to_string(batches_per_epoch()) + " batches: different data?)");
  pos_ = p;
  shuffle();
}

std::vector<size_t> BatchSampler::slice(const std::vector<size_t>& batch, int rank, int world) {
  if (world < 1 || rank < 0 || rank >= world)
    throw Error("batch sampler", "rank " + std::to_string(rank) + " of world " + std::to_string(world));
  const size_t n = batch.size(), w = static_cast<size_t>(world), r = static_cast<size_t>(rank);
  const size_t begin = r * n / w, end = (r + 1) * n / w;
  return {batch.begin() + static_cast<std::ptrdiff_t>(begin), batch.begin() + static_cast<std::ptrdiff_t>(end)};
}

void BatchSampler::check_world(int64_t batch, int world) {
  if (world < 1) throw Error("train.batch", "the world size must be >= 1 (got " + std::to_string(world) + ")");
  if (world == 1) return;
  const int64_t w = world, fits = (batch + w - 1) / w * w;
  if (batch < w)
    throw Error("train.batch", "the global batch " + std::to_string(batch) + " is smaller than the " + std::to_string(w) +
                                   " ranks: each rank needs a share of every batch (--batch " + std::to_string(fits) + ", or fewer ranks)");
  if (batch % w != 0)
    throw Error("train.batch", "the global batch " + std::to_string(batch) + " does not divide over " + std::to_string(w) +
                                   " ranks: each rank takes an equal share of every batch (--batch " + std::to_string(fits) +
                                   ", or a world size that divides it)");
}

}  // namespace vtla::train
