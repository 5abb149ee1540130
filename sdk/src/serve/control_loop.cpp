// The real-time control loop (vtla/serve/control_loop.hpp): the control thread paces ticks on
// steady_clock and never waits for inference; one worker thread predicts chunks, one at a time,
// handing them back through a mailbox that both threads lock only to post or take.
#include "vtla/serve/control_loop.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>

#include "policy/chunk_seed.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/types.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/serve/chunk_queue.hpp"

namespace vtla {

RobotInterface::~RobotInterface() = default;

namespace {

using Clock = std::chrono::steady_clock;

double ms_between(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

void check_options(const ControlLoopOptions& o) {
  const std::string where = "control loop";
  if (!(o.rate_hz > 0) || !std::isfinite(o.rate_hz)) throw Error(where, "rate_hz must be > 0, got " + std::to_string(o.rate_hz));
  if (o.execute_horizon < 0) throw Error(where, "execute_horizon must be >= 0 (0 = the whole chunk), got " + std::to_string(o.execute_horizon));
  if (!(o.threshold >= 0 && o.threshold <= 1))
    throw Error(where, "threshold is a fraction of the executed horizon in [0, 1], got " + std::to_string(o.threshold));
  if (!(o.ensemble_m >= 0) || !std::isfinite(o.ensemble_m)) throw Error(where, "ensemble_m must be >= 0, got " + std::to_string(o.ensemble_m));
  if (!(o.inference_delay_ms >= 0) || !std::isfinite(o.inference_delay_ms))
    throw Error(where, "inference_delay_ms must be >= 0, got " + std::to_string(o.inference_delay_ms));
  if (o.history < 1) throw Error(where, "history must be >= 1, got " + std::to_string(o.history));
}

}  // namespace

struct ControlLoop::Impl {
  struct Job {
    std::vector<Observation> observations;
    RobotState state;
    int64_t tick = 0, index = 0;
    uint64_t seed = 0;
    Clock::time_point asked;
  };
  struct Result {
    int64_t tick = 0;
    std::vector<EffectorCommand> commands;
    std::exception_ptr error;
    double ms = 0;
  };

  Predictor predictor;
  ControlLoopOptions opt;
  ChunkQueue queue;
  ControlStats stats;

  // Shared with the worker, under mu.
  std::mutex mu;
  std::condition_variable cv;
  std::optional<Job> job;        // handed over, not yet taken by the worker
  std::optional<Result> result;  // predicted, not yet taken by the control thread
  bool busy = false;             // the worker is predicting
  bool quit = false;
  std::thread worker;

  // The control thread's.
  std::atomic<bool> stop_flag{false};
  bool in_flight = false, flight_late = false;
  int64_t k = 0, next_index = 0;
  int64_t horizon = 0;  // the executed steps per chunk (known from the first chunk)
  uint64_t seed = 0;
  std::deque<Observation> history;
  bool observed_this_tick = false;
  EffectorCommand last;
  Clock::time_point t0, prev_wake;
  std::chrono::nanoseconds period{0};

  Impl(Predictor p, ControlLoopOptions o)
      : predictor(std::move(p)), opt(o), queue(ChunkQueueOptions{o.ensemble, o.ensemble_m}) {
    period = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(1.0 / opt.rate_hz));
    worker = std::thread([this] { work(); });
  }

  ~Impl() {
    {
      std::lock_guard<std::mutex> g(mu);
      quit = true;
      job.reset();
    }
    cv.notify_all();
    worker.join();
  }

  void work() {
    for (;;) {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait(lock, [&] { return quit || job.has_value(); });
      if (quit) return;
      Job j = std::move(*job);
      job.reset();
      busy = true;
      lock.unlock();
      Result r;
      r.tick = j.tick;
      try {
        r.commands = predictor(PredictRequest{j.observations, j.state, j.tick, j.index, j.seed});
        if (opt.inference_delay_ms > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(opt.inference_delay_ms));
      } catch (...) {
        r.error = std::current_exception();
      }
      r.ms = ms_between(j.asked, Clock::now());
      lock.lock();
      result = std::move(r);
      busy = false;
      cv.notify_all();
    }
  }

  // Waits until the worker is idle and discards what it predicted.
  void wait_idle() {
    std::unique_lock<std::mutex> lock(mu);
    job.reset();
    cv.wait(lock, [&] { return !busy; });
    result.reset();
    in_flight = false;
  }

  void observe(RobotInterface& robot) {
    if (observed_this_tick) return;
    history.push_back(robot.observe());
    while (history.size() > static_cast<size_t>(opt.history)) history.pop_front();
    observed_this_tick = true;
  }

  void request(RobotInterface& robot) {
    observe(robot);
    Job j;
    // The first observation stands in for the steps before it (as training pads them).
    for (size_t i = history.size(); i < static_cast<size_t>(opt.history); ++i) j.observations.push_back(history.front());
    j.observations.insert(j.observations.end(), history.begin(), history.end());
    j.state = robot.state();
    j.tick = k;
    j.index = next_index++;
    j.seed = seed;
    j.asked = Clock::now();
    {
      std::lock_guard<std::mutex> g(mu);
      job = std::move(j);
    }
    cv.notify_all();
    in_flight = true;
    flight_late = false;
  }

  bool due() const {
    const int64_t left = queue.remaining(k);
    if (opt.mode == InferenceMode::Sync || opt.threshold == 0) return left == 0;
    return static_cast<double>(left) <= opt.threshold * static_cast<double>(horizon) + 1e-9;
  }

  // Queues a chunk that came back (at tick k).
  void integrate(Result r) {
    in_flight = false;
    if (r.error) std::rethrow_exception(r.error);
    ++stats.chunks_predicted;
    stats.inference_ms.push_back(r.ms);
    if (r.commands.empty()) throw Error("control loop", "the predictor returned an empty chunk (chunk " + std::to_string(stats.chunks_predicted - 1) + ")");
    if (horizon > 0 && static_cast<int64_t>(r.commands.size()) > horizon) r.commands.resize(static_cast<size_t>(horizon));
    stats.dropped_steps += queue.add(r.tick, r.commands, k);
  }

  void poll() {
    std::optional<Result> r;
    {
      std::lock_guard<std::mutex> g(mu);
      r.swap(result);
    }
    if (r) integrate(std::move(*r));
  }

  void start(RobotInterface& robot, uint64_t run_seed) {
    wait_idle();
    queue.clear();
    stats = ControlStats{};
    stats.rate_hz = opt.rate_hz;
    k = 0;
    next_index = 0;
    horizon = 0;
    seed = run_seed;
    history.clear();
    observed_this_tick = false;
    request(robot);
    std::optional<Result> r;
    {
      std::unique_lock<std::mutex> lock(mu);
      cv.wait(lock, [&] { return result.has_value(); });
      r.swap(result);
    }
    if (!r->error) {
      const int64_t n = static_cast<int64_t>(r->commands.size());
      if (opt.execute_horizon > n && n > 0)
        throw Error("control loop", "execute_horizon " + std::to_string(opt.execute_horizon) + " exceeds the chunk's " +
                                        std::to_string(n) + " steps (0 = the whole chunk)");
      horizon = opt.execute_horizon > 0 ? opt.execute_horizon : n;
    }
    integrate(std::move(*r));
    t0 = Clock::now();
  }

  EffectorCommand tick(RobotInterface& robot) {
    // 1. Ask for the next chunk when due, from the robot as the last command left it (tick 0's
    // observation is start()'s).
    if (opt.history > 1) observe(robot);
    if (!in_flight && due()) request(robot);
    // 2. Wait for this tick's deadline.
    Clock::time_point deadline = t0 + k * period;
    if (Clock::now() < deadline) std::this_thread::sleep_until(deadline);
    const Clock::time_point wake = Clock::now();
    if (wake - deadline > period / 2) {
      ++stats.overruns;
      t0 = wake - k * period;  // no burst of catch-up ticks
    }
    if (k > 0) stats.jitter_ms.push_back(ms_between(prev_wake, wake) - std::chrono::duration<double, std::milli>(period).count());
    prev_wake = wake;
    // 3. A chunk that came back joins the queue by its observation's tick.
    poll();
    // 4. This tick's command, or the watchdog's: the last executed one again.
    if (std::optional<EffectorCommand> c = queue.take(k)) {
      last = std::move(*c);
    } else {
      ++stats.held_ticks;
      if (in_flight && !flight_late) {
        ++stats.late_chunks;
        flight_late = true;
      }
    }
    ++k;
    ++stats.ticks;
    observed_this_tick = false;
    return last;
  }
};

ControlLoop::ControlLoop(Predictor predictor, ControlLoopOptions options) {
  if (!predictor) throw Error("control loop", "no predictor");
  check_options(options);
  impl_ = std::make_unique<Impl>(std::move(predictor), options);
}

ControlLoop::~ControlLoop() = default;

void ControlLoop::start(RobotInterface& robot, uint64_t seed) { impl_->start(robot, seed); }
EffectorCommand ControlLoop::tick(RobotInterface& robot) { return impl_->tick(robot); }

ControlStats ControlLoop::finish() {
  impl_->wait_idle();
  return impl_->stats;
}

ControlStats ControlLoop::run(RobotInterface& robot, int64_t max_ticks, uint64_t seed) {
  impl_->stop_flag = false;
  start(robot, seed);
  while (!impl_->stop_flag && (max_ticks < 0 || impl_->k < max_ticks) && !robot.done()) robot.send(tick(robot));
  return finish();
}

void ControlLoop::stop() { impl_->stop_flag = true; }
const ControlStats& ControlLoop::stats() const { return impl_->stats; }
int64_t ControlLoop::ticks() const { return impl_->k; }
bool ControlLoop::in_flight() const { return impl_->in_flight; }
const ControlLoopOptions& ControlLoop::options() const { return impl_->opt; }

Predictor policy_predictor(std::shared_ptr<Policy> policy, PolicyPredictorOptions options) {
  if (!policy) throw Error("control loop", "policy_predictor: no policy");
  policy->train(false);
  return [policy, options](const PredictRequest& r) {
    const Observation stacked = r.observations.size() > 1 ? stack_history(r.observations) : Observation{};
    const Observation& obs = r.observations.size() > 1 ? stacked : r.observations.at(0);
    ActOptions ao;
    ao.steps = options.flow_steps;
    ao.seed = detail::chunk_noise_seed(options.seed, r.seed, r.index);  // as PolicyController seeds its chunks
    ActionChunk chunk = policy->act(obs, {r.state}, ao);
    return std::move(chunk.commands.at(0));
  };
}

}  // namespace vtla
