// Worker threads with a bounded prefetch window (loader.hpp).
#include "vtla/train/loader.hpp"

namespace vtla::train {

Loader::Loader(Indices indices, Build build, int64_t first_step, int workers, int prefetch)
    : indices_(std::move(indices)), build_(std::move(build)), prefetch_(std::max(1, prefetch)), next_claim_(first_step),
      consumed_(first_step) {
  for (int i = 0; i < workers; ++i) threads_.emplace_back([this] { work(); });
}

Loader::~Loader() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  for (auto& t : threads_) t.join();
}

void Loader::work() {
  for (;;) {
    int64_t step;
    std::vector<size_t> idx;
    {
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [&] { return stop_ || next_claim_ < consumed_ + prefetch_; });
      if (stop_) return;
      step = next_claim_++;
      try {
        idx = indices_(step);
      } catch (...) {
        failed_[step] = std::current_exception();
        cv_.notify_all();
        continue;
      }
    }
    try {
      TrainBatch b = build_(step, idx);
      std::lock_guard<std::mutex> lock(mu_);
      ready_.emplace(step, std::move(b));
    } catch (...) {
      std::lock_guard<std::mutex> lock(mu_);
      failed_[step] = std::current_exception();
    }
    cv_.notify_all();
  }
}

TrainBatch Loader::get(int64_t step) {
  if (threads_.empty()) {  // no workers: build on the caller's thread
    consumed_ = step + 1;
    return build_(step, indices_(step));
  }
  std::unique_lock<std::mutex> lock(mu_);
  consumed_ = step;
  cv_.notify_all();
  cv_.wait(lock, [&] { return ready_.count(step) || failed_.count(step); });
  if (failed_.count(step)) std::rethrow_exception(failed_[step]);
  TrainBatch b = std::move(ready_.at(step));
  ready_.erase(step);
  consumed_ = step + 1;
  cv_.notify_all();
  return b;
}

}  // namespace vtla::train
