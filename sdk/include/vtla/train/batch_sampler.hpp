#pragma once
// The order a run visits its training samples (docs/training.md, "Data"): each epoch a permutation
// of the sample indices drawn from (seed, epoch) alone, cut into global batches; a tail shorter
// than a batch is dropped. The position (epoch, batch within it) is all a checkpoint needs to
// resume the exact sequence. With several ranks every rank draws the same permutation and takes
// its contiguous slice of each global batch, so the union over ranks is the one-process batch.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "vtla/export.hpp"

namespace vtla::train {

class VTLA_API BatchSampler {
 public:
  struct Position {
    int64_t epoch = 0;
    int64_t batch = 0;  // batches already taken in this epoch
  };

  // Error when `samples` < `batch` (not one batch to draw) or batch < 1.
  BatchSampler(size_t samples, int64_t batch, uint64_t seed);
  std::vector<size_t> next();  // the next global batch (indices into the dataset)
  Position position() const noexcept { return pos_; }
  void seek(Position p);       // continue from a saved position
  int64_t batches_per_epoch() const noexcept;

  // Rank `rank` of `world`'s part of a global batch: a contiguous slice, sizes differing by at most one.
  static std::vector<size_t> slice(const std::vector<size_t>& batch, int rank, int world);
  // Data-parallel training needs equal slices: Error unless `world` ranks divide a global batch
  // of `batch` (so world <= batch), naming both and a batch that would.
  static void check_world(int64_t batch, int world);

 private:
  void shuffle();
  size_t samples_;
  int64_t batch_;
  uint64_t seed_;
  Position pos_;
  std::vector<size_t> order_;
};

}  // namespace vtla::train
