// The episode worker pool (vtla/tasks/pool.hpp): workers take plan entries in order, finished episodes
// wait in a map until every earlier one is delivered, and a bounded lookahead keeps a fast worker
// from running (and holding recorded episodes) far ahead of the slowest.
#include "vtla/tasks/pool.hpp"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <map>
#include <mutex>
#include <thread>

#include "vtla/core/error.hpp"

namespace vtla::tasks {

EpisodeRecorder::~EpisodeRecorder() = default;

namespace {

struct PoolState {
  std::mutex mu;
  std::condition_variable cv;
  size_t next_start = 0, next_deliver = 0, lookahead = 2;
  std::map<size_t, EpisodeResult> finished;
  bool stop = false;
  int running = 0;                 // workers not yet exited
  std::exception_ptr fatal;        // a worker's setup or output error: ends the run
};

std::string what_of(std::exception_ptr e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "unknown exception";
  }
}

void fail_run(PoolState& s, std::exception_ptr e) {
  std::lock_guard<std::mutex> g(s.mu);
  if (!s.fatal) s.fatal = e;
  s.stop = true;
  s.cv.notify_all();
}

void worker_loop(int w, const std::vector<EpisodePlan>& plan, const PoolSpec& spec, PoolState& s) {
  std::unique_ptr<TaskEnv> env;
  std::unique_ptr<Controller> controller;
  for (;;) {
    size_t i = 0;
    {
      std::unique_lock<std::mutex> lock(s.mu);
      s.cv.wait(lock, [&] { return s.stop || s.next_start >= plan.size() || s.next_start < s.next_deliver + s.lookahead; });
      if (s.stop || s.next_start >= plan.size()) break;
      i = s.next_start++;
    }
    try {
      if (!env) env = spec.make_env(w);
      if (!controller) controller = spec.make_controller(w);
      if (!env || !controller) throw Error("worker pool", "make_env / make_controller returned nothing");
    } catch (...) {
      fail_run(s, std::current_exception());
      break;
    }
    EpisodeResult r;
    r.plan = plan[i];
    r.worker = w;
    std::unique_ptr<EpisodeRecorder> recorder;
    try {
      if (spec.make_recorder) recorder = spec.make_recorder(plan[i]);
    } catch (...) {
      fail_run(s, std::current_exception());
      break;
    }
    Episode ep;
    std::function<void(TaskEnv&, const Eigen::VectorXd&)> hook;
    if (recorder) hook = [&](TaskEnv& e, const Eigen::VectorXd& a) { recorder->step(e, a); };
    bool threw = false;
    try {
      r.metrics = run_episode(*env, *controller, plan[i].object, plan[i].seed, plan[i].cell, spec.record ? &ep : nullptr, hook);
    } catch (...) {
      // A MuJoCo error may leave the scene inconsistent: this worker starts afresh.
      r.metrics = eval::EpisodeMetrics{};
      r.metrics.object = plan[i].object;
      r.metrics.failure = "error: " + what_of(std::current_exception());
      threw = true;
    }
    r.metrics.episode = plan[i].index;
    if (spec.record && !threw) r.episode = std::move(ep);
    try {
      if (recorder && !threw) recorder->finish(*env, r.metrics);
    } catch (...) {
      fail_run(s, std::current_exception());
      break;
    }
    if (threw) env.reset(), controller.reset();
    std::lock_guard<std::mutex> g(s.mu);
    s.finished.emplace(i, std::move(r));
    s.cv.notify_all();
  }
  std::lock_guard<std::mutex> g(s.mu);
  --s.running;
  s.cv.notify_all();
}

}  // namespace

size_t run_pool(const std::vector<EpisodePlan>& plan, const PoolSpec& spec, const std::function<bool(EpisodeResult&)>& on_result) {
  if (!spec.make_env || !spec.make_controller) throw Error("worker pool", "make_env and make_controller are required");
  if (spec.workers < 1) throw Error("worker pool", std::to_string(spec.workers) + " workers (at least 1)");
  if (plan.empty()) return 0;
  const int n = std::min<int>(spec.workers, static_cast<int>(plan.size()));
  PoolState s;
  s.lookahead = static_cast<size_t>(spec.lookahead > 0 ? spec.lookahead : 2 * n);
  s.running = n;
  std::vector<std::thread> threads;
  threads.reserve(static_cast<size_t>(n));
  for (int w = 0; w < n; ++w) threads.emplace_back(worker_loop, w, std::cref(plan), std::cref(spec), std::ref(s));
  size_t delivered = 0;
  std::exception_ptr caller_error;
  try {
    for (;;) {
      EpisodeResult r;
      {
        std::unique_lock<std::mutex> lock(s.mu);
        s.cv.wait(lock, [&] { return s.fatal || s.finished.count(s.next_deliver) || s.running == 0; });
        if (s.fatal) break;
        auto it = s.finished.find(s.next_deliver);
        if (it == s.finished.end()) break;  // every worker left (stopped)
        r = std::move(it->second);
        s.finished.erase(it);
        ++s.next_deliver;
        s.cv.notify_all();
      }
      ++delivered;
      if (!on_result(r) || delivered == plan.size()) break;
    }
  } catch (...) {
    caller_error = std::current_exception();
  }
  {
    std::lock_guard<std::mutex> g(s.mu);
    s.stop = true;
    s.cv.notify_all();
  }
  for (auto& t : threads) t.join();
  if (caller_error) std::rethrow_exception(caller_error);
  if (s.fatal) std::rethrow_exception(s.fatal);
  return delivered;
}

std::vector<eval::EpisodeMetrics> run_pool(const std::vector<EpisodePlan>& plan, const PoolSpec& spec) {
  std::vector<eval::EpisodeMetrics> out;
  out.reserve(plan.size());
  run_pool(plan, spec, [&](EpisodeResult& r) {
    out.push_back(r.metrics);
    return true;
  });
  return out;
}

}  // namespace vtla::tasks
