// The tick-indexed command queue of the control loop (vtla/serve/chunk_queue.hpp).
#include "vtla/serve/chunk_queue.hpp"

#include <algorithm>

#include "vtla/serve/temporal_ensemble.hpp"

namespace vtla {

ChunkQueue::ChunkQueue(ChunkQueueOptions options) : options_(options) {
  ensemble_weights(1, options_.ensemble_m);  // checks m
}

void ChunkQueue::drop_before(int64_t now) {
  while (!slots_.empty() && first_ < now) {
    slots_.pop_front();
    ++first_;
  }
  if (slots_.empty()) first_ = now;
}

int ChunkQueue::add(int64_t start, const std::vector<EffectorCommand>& steps, int64_t now) {
  const int64_t n = static_cast<int64_t>(steps.size());
  const int64_t stale = std::clamp<int64_t>(now - start, 0, n);
  drop_before(now);
  if (!options_.ensemble) slots_.clear(), first_ = now;
  for (int64_t i = stale; i < n; ++i) {
    const int64_t t = start + i;  // >= now
    while (first_ + static_cast<int64_t>(slots_.size()) <= t) slots_.emplace_back();
    slots_[static_cast<size_t>(t - first_)].push_back(steps[static_cast<size_t>(i)]);
  }
  return static_cast<int>(stale);
}

std::optional<EffectorCommand> ChunkQueue::take(int64_t now) {
  drop_before(now);
  std::optional<EffectorCommand> out;
  if (!slots_.empty() && first_ == now && !slots_.front().empty()) {
    const auto& p = slots_.front();
    out = p.size() == 1 ? p.front() : blend_commands(p, ensemble_weights(p.size(), options_.ensemble_m));
  }
  drop_before(now + 1);
  return out;
}

int64_t ChunkQueue::remaining(int64_t now) const {
  int64_t n = 0;
  for (size_t i = 0; i < slots_.size(); ++i)
    if (first_ + static_cast<int64_t>(i) >= now && !slots_[i].empty()) ++n;
  return n;
}

size_t ChunkQueue::predictions(int64_t t) const {
  if (t < first_ || t >= first_ + static_cast<int64_t>(slots_.size())) return 0;
  return slots_[static_cast<size_t>(t - first_)].size();
}

void ChunkQueue::clear() {
  slots_.clear();
  first_ = 0;
}

}  // namespace vtla
