#pragma once
// A real-time control loop (docs/deploy.md): runs a policy against a RobotInterface at a fixed rate,
// executing action chunks while the next one is predicted on a worker thread (LeRobot's async
// inference). The control thread never waits for inference: each tick it sends a command, the
// chunk's next step or, when the queue ran dry, the last executed command again (the watchdog).
//
//   ControlLoopOptions o;
//   o.rate_hz = 30; o.threshold = 0.5;                      // async: ask at half a chunk left
//   ControlLoop loop(policy_predictor(policy), o);
//   ControlStats s = loop.run(robot, /*max_ticks=*/30 * 60);  // 60 s, or until robot.done()
//   std::cout << s.summary();
//
// A tick k (deadline t0 + k / rate on std::chrono::steady_clock):
//   1. request: when no chunk is in flight and the queue is due (async: its remaining actions, from
//      tick k on, are <= threshold x horizon; sync: none remain), observe the robot and hand the
//      observation (and the joint state) to the worker. The observation is indexed k: it is the
//      robot as it is after tick k-1's command, the latest that tick k's command can react to;
//   2. sleep until the deadline (the inference runs meanwhile);
//   3. a chunk that came back is queued by its observation's tick (ChunkQueue): steps for ticks
//      before k are stale and dropped; the rest replaces the queue (or joins it, ensembling);
//   4. the command for tick k: the queue's, else the last executed one again (a held tick; the
//      chunk in flight counts once as late). The caller of tick() sends it (run() does).
// Before tick 0, start() predicts the first chunk from the robot's first observation, waiting for
// it before the clock starts (the robot is idle then), so no tick ever lacks a command.
// A tick that begins more than half a period late re-anchors the grid at itself (an overrun: no
// burst of catch-up ticks). Chunks are indexed by ticks, so indexing does not depend on the clock.
//
// No LibTorch in this header; Policy and Observation are only declared.
#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "vtla/core/robot_types.hpp"
#include "vtla/export.hpp"
#include "vtla/serve/control_stats.hpp"
#include "vtla/serve/robot_interface.hpp"

namespace vtla {

class Policy;
struct Observation;

// What the worker thread asks the predictor for: the observation steps (oldest first; one unless
// ControlLoopOptions::history > 1), the joint state measured with the newest, the tick it was taken
// at, the chunk's index in this run (0 = the first) and the run's seed (start()'s): a predictor
// that samples noise derives each chunk's from (seed, index).
struct VTLA_API PredictRequest {
  const std::vector<Observation>& observations;
  const RobotState& state;
  int64_t tick = 0;
  int64_t index = 0;
  uint64_t seed = 0;
};
// Predicts one chunk of decoded commands (step i for tick request.tick + i). Runs on the worker
// thread; an exception it throws is rethrown on the control thread at the next tick.
using Predictor = std::function<std::vector<EffectorCommand>(const PredictRequest& request)>;

enum class InferenceMode { Async, Sync };

struct VTLA_API ControlLoopOptions {
  double rate_hz = 30.0;
  // Steps of each chunk that may execute (0 = all of it); the rest is never queued.
  int execute_horizon = 0;
  InferenceMode mode = InferenceMode::Async;
  // Async: request the next chunk when the queue's remaining actions (this tick's included) are
  // <= threshold x the executed horizon: a fraction in [0, 1], like LeRobot's chunk_size_threshold
  // (0.5 there too). 0 behaves as Sync; 1 requests whenever no chunk is in flight. Pick it so that
  // threshold x horizon covers the inference latency in ticks.
  double threshold = 0.5;
  // ACT's temporal ensembling of overlapping chunks, w_i = exp(-m i) with i = 0 the oldest
  // prediction (vtla/serve/temporal_ensemble.hpp). Off: a newer chunk replaces the queue.
  bool ensemble = false;
  double ensemble_m = 0.01;
  // Added to every inference on the worker thread (a slowed policy, to test latency handling) [ms].
  double inference_delay_ms = 0;
  // Observation steps per request (Policy::history(); Diffusion Policy: 2). Above 1 the loop
  // observes every tick and hands the predictor the latest `history` (the first repeated at the start).
  int history = 1;
};

class VTLA_API ControlLoop {
 public:
  // Starts the worker thread. Error for a rate <= 0, a threshold outside [0, 1], a negative
  // horizon, delay or ensemble_m, history < 1, or no predictor.
  ControlLoop(Predictor predictor, ControlLoopOptions options = {});
  ~ControlLoop();  // waits for an inference in flight, then stops the worker
  ControlLoop(const ControlLoop&) = delete;
  ControlLoop& operator=(const ControlLoop&) = delete;

  // start(); send(tick()) until robot.done() or max_ticks ticks (< 0: no limit) or stop(); finish().
  ControlStats run(RobotInterface& robot, int64_t max_ticks = -1, uint64_t seed = 0);

  // The step-wise form (an episode runner that sends commands itself):
  // A new run: waits for any inference in flight (discarded), empties the queue, resets the stats,
  // predicts the first chunk from robot.observe() (blocking) and starts the clock at tick 0.
  void start(RobotInterface& robot, uint64_t seed = 0);
  // One tick (steps 1-4 above): returns the command for the caller to send now.
  EffectorCommand tick(RobotInterface& robot);
  // Waits for an inference in flight (its chunk is discarded) and returns the run's statistics.
  ControlStats finish();

  void stop();  // thread-safe: run() returns after the current tick
  const ControlStats& stats() const;  // the current run's so far (control thread only)
  int64_t ticks() const;              // ticks executed in this run
  bool in_flight() const;             // a chunk is being predicted
  const ControlLoopOptions& options() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

struct VTLA_API PolicyPredictorOptions {
  int flow_steps = 0;  // flow/diffusion steps per chunk; 0 = the head's default
  uint64_t seed = 0;   // mixed with each request's seed for the chunk's noise
};
// A Predictor over a Policy: stacks the observation steps (stack_history) when there are several,
// then Policy::act decodes the chunk (IK included) from the request's joint state; batch element 0.
// The policy is put in eval mode. Set ControlLoopOptions::history to policy->history().
VTLA_API Predictor policy_predictor(std::shared_ptr<Policy> policy, PolicyPredictorOptions options = {});

}  // namespace vtla
