#pragma once
// Batches built ahead of the training step (docs/training.md, "Data"): `workers` threads build
// the batches of the next steps, at most `prefetch` ahead of the one the trainer waits for. A
// step's batch depends only on the step (its indices come from the sampler in step order, its
// augmentation from a per-step seed), so threads change when a batch is ready, never what it is.
// An error building a batch is rethrown by get() for that step.
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "vtla/export.hpp"
#include "vtla/train/train_batch.hpp"

namespace vtla::train {

class VTLA_API Loader {
 public:
  // `indices(step)` is called in step order (under a lock); `build(step, indices)` on any thread.
  using Indices = std::function<std::vector<size_t>(int64_t step)>;
  using Build = std::function<TrainBatch(int64_t step, const std::vector<size_t>& indices)>;
  Loader(Indices indices, Build build, int64_t first_step, int workers, int prefetch);
  ~Loader();
  Loader(const Loader&) = delete;
  Loader& operator=(const Loader&) = delete;

  // The batch of `step`; steps must be asked for in order from first_step.
  TrainBatch get(int64_t step);

 private:
  void work();
  Indices indices_;
  Build build_;
  int prefetch_;
  std::mutex mu_;
  std::condition_variable cv_;
  int64_t next_claim_;   // the next step a worker may take
  int64_t consumed_;     // the step get() waits for
  bool stop_ = false;
  std::map<int64_t, TrainBatch> ready_;
  std::map<int64_t, std::exception_ptr> failed_;
  std::vector<std::thread> threads_;
};

}  // namespace vtla::train
