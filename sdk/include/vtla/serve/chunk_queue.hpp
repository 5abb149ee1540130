#pragma once
// The commands waiting to execute, indexed by control tick (vtla::ControlLoop's queue). A chunk is
// indexed by the tick of the observation it was predicted from: its step i is the command for tick
// start + i. A chunk that arrives d ticks late has its first d steps in the past: they are dropped
// (as LeRobot's async inference aggregates by timestep). Without ensembling, a newer chunk replaces
// the queue from the current tick on; with ensembling (vtla/serve/temporal_ensemble.hpp) every
// chunk's prediction for a tick is kept, oldest first, and take() blends them. Sim-free, no LibTorch.
//
//   ChunkQueue q;                    // replace mode
//   q.add(/*start=*/10, cmds, /*now=*/12);   // cmds[0], cmds[1] are stale: dropped, returns 2
//   std::optional<EffectorCommand> c = q.take(12);  // cmds[2]
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "vtla/core/robot_types.hpp"
#include "vtla/export.hpp"

namespace vtla {

struct VTLA_API ChunkQueueOptions {
  bool ensemble = false;     // keep overlapping predictions and blend them (ACT's temporal ensembling)
  double ensemble_m = 0.01;  // w_i = exp(-m i), i = 0 the oldest prediction
};

class VTLA_API ChunkQueue {
 public:
  explicit ChunkQueue(ChunkQueueOptions options = {});

  // Adds the commands predicted for ticks start, start+1, ... at tick `now`. Steps for ticks before
  // `now` are stale and dropped; returns how many were (at most steps.size()). Replace mode: what
  // was queued from `now` on is discarded first. Ensemble mode: each tick from `now` on gains one
  // more prediction (the newest).
  int add(int64_t start, const std::vector<EffectorCommand>& steps, int64_t now);
  // The command for tick `now` (the blend of its predictions when ensembling), forgetting every tick
  // up to and including `now`; nullopt when no chunk covers `now` (the queue ran dry).
  std::optional<EffectorCommand> take(int64_t now);
  // The ticks from `now` on that have a command: the queue's remaining actions.
  int64_t remaining(int64_t now) const;
  // The predictions queued for tick `t`, oldest first (ensemble mode holds several).
  size_t predictions(int64_t t) const;
  void clear();
  const ChunkQueueOptions& options() const { return options_; }

 private:
  void drop_before(int64_t now);
  ChunkQueueOptions options_;
  int64_t first_ = 0;                                // the tick of slots_[0]
  std::deque<std::vector<EffectorCommand>> slots_;   // one per tick, each the predictions oldest first
};

}  // namespace vtla
