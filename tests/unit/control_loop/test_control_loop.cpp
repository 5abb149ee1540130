// The real-time control loop (vtla/serve/control_loop.hpp) without a simulator or a policy: the
// tick-indexed chunk queue (stale steps, replacement), ACT's temporal ensembling (weights, command
// blending, quaternion sign alignment), the statistics, and ControlLoop against a fake robot with
// fake predictors whose commands carry the tick they are meant for (gripper_width = that tick), so
// every sent command can be checked: fresh ones for their own tick, held ones equal to the last.
// Rates are high (200 Hz) and runs short; assertions are on counters and logic, with wide margins
// wherever wall time matters (the machine is shared).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "error_of.hpp"
#include "vtla/core/types.hpp"
#include "vtla/serve/chunk_queue.hpp"
#include "vtla/serve/control_loop.hpp"
#include "vtla/serve/temporal_ensemble.hpp"

namespace vtla {
namespace {

// A command for tick `t`, predicted at tick `from` as chunk `index`.
EffectorCommand cmd_for(int64_t t, int64_t from = 0, int64_t index = 0) {
  EffectorCommand c;
  c.gripper_width = static_cast<double>(t);
  c.effector_q = Eigen::Vector2d(static_cast<double>(from), static_cast<double>(index));
  c.tool_pose.translation() = Eigen::Vector3d(static_cast<double>(t), 0, 0);
  return c;
}

std::vector<EffectorCommand> chunk_from(int64_t start, int n, int64_t index = 0) {
  std::vector<EffectorCommand> v;
  for (int i = 0; i < n; ++i) v.push_back(cmd_for(start + i, start, index));
  return v;
}

// Records what it is sent; its observation's prompt is the number of commands sent so far, which is
// the tick the loop indexes that observation by.
struct FakeRobot : RobotInterface {
  std::vector<EffectorCommand> sent;
  int observations = 0;
  Observation observe() override {
    ++observations;
    Observation o;
    o.prompt = {std::to_string(sent.size())};
    return o;
  }
  RobotState state() override {
    RobotState s;
    s.arm_q = Eigen::VectorXd::Constant(1, static_cast<double>(sent.size()));
    return s;
  }
  void send(const EffectorCommand& c) override { sent.push_back(c); }
};

// A chunk of n steps for the request's tick, taking `ms` (sleep) to predict.
Predictor fake_predictor(int n, double ms = 0) {
  return [n, ms](const PredictRequest& r) {
    // The observation and the joint state the loop handed over are the robot's at the request's tick.
    if (std::stoll(r.observations.back().prompt.at(0)) != r.tick) throw std::runtime_error("observation of another tick");
    if (r.state.arm_q[0] != static_cast<double>(r.tick)) throw std::runtime_error("state of another tick");
    if (ms > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(ms));
    return chunk_from(r.tick, n, r.index);
  };
}

// Checks every sent command: one for its own tick (fresh) or a repeat of the previous (held).
// Returns the held count.
int64_t check_sent(const std::vector<EffectorCommand>& sent) {
  int64_t held = 0;
  for (size_t t = 0; t < sent.size(); ++t) {
    const double w = sent[t].gripper_width;
    if (std::abs(w - static_cast<double>(t)) < 1e-6) continue;
    ++held;
    EXPECT_GT(t, 0u) << "tick 0 always has the first chunk's step 0";
    if (t == 0) continue;
    EXPECT_EQ(w, sent[t - 1].gripper_width) << "tick " << t << " is neither its own command nor the last one held";
    EXPECT_TRUE(sent[t].effector_q == sent[t - 1].effector_q);
    EXPECT_TRUE(sent[t].tool_pose.isApprox(sent[t - 1].tool_pose));
  }
  return held;
}

// ---- ChunkQueue ----

TEST(ChunkQueue, StaleStepsOfALateChunkAreDropped) {
  ChunkQueue q;
  EXPECT_FALSE(q.take(0).has_value());
  EXPECT_EQ(q.add(10, chunk_from(10, 5), 12), 2);  // predicted at tick 10, arriving at 12
  EXPECT_EQ(q.remaining(12), 3);
  auto c = q.take(12);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->gripper_width, 12);
  EXPECT_EQ(q.remaining(13), 2);
  EXPECT_EQ(q.add(0, chunk_from(0, 5), 20), 5);  // entirely in the past
  EXPECT_EQ(q.remaining(20), 0);
  EXPECT_FALSE(q.take(20).has_value());
}

TEST(ChunkQueue, NewerChunkReplacesTheQueueFromNow) {
  ChunkQueue q;
  q.add(0, chunk_from(0, 10, /*index=*/0), 0);
  ASSERT_EQ(q.take(0)->gripper_width, 0);
  ASSERT_EQ(q.take(1)->gripper_width, 1);
  EXPECT_EQ(q.add(1, chunk_from(1, 3, /*index=*/1), 2), 1);  // ticks 2, 3 from the new chunk, 4.. gone
  EXPECT_EQ(q.remaining(2), 2);
  EXPECT_EQ(q.predictions(3), 1u);
  auto c = q.take(2);
  EXPECT_EQ(c->gripper_width, 2);
  EXPECT_EQ(c->effector_q[1], 1);  // chunk 1's
  q.take(3);
  EXPECT_FALSE(q.take(4).has_value());
}

TEST(ChunkQueue, EnsembleKeepsAndBlendsOverlappingPredictions) {
  ChunkQueue q({/*ensemble=*/true, /*m=*/0.5});
  q.add(0, chunk_from(0, 4, 0), 0);
  q.add(0, chunk_from(0, 6, 1), 1);  // step 0 stale; ticks 1..3 overlap, 4..5 only chunk 1
  EXPECT_EQ(q.predictions(1), 2u);
  EXPECT_EQ(q.predictions(4), 1u);
  EXPECT_EQ(q.remaining(1), 5);
  auto c = q.take(1);
  ASSERT_TRUE(c);
  const std::vector<double> w = ensemble_weights(2, 0.5);
  EXPECT_NEAR(c->gripper_width, 1.0, 1e-12);
  EXPECT_NEAR(c->effector_q[1], w[1] * 1.0, 1e-12);  // index 0 (oldest) with w0, index 1 with w1
  EXPECT_NEAR(q.take(4).value_or(EffectorCommand{}).effector_q[1], 1.0, 1e-12);
}

// ---- Temporal ensembling ----

TEST(TemporalEnsemble, WeightsAreActsExponentialOldestFirst) {
  const auto w = ensemble_weights(3, 0.01);
  ASSERT_EQ(w.size(), 3u);
  const double z = 1 + std::exp(-0.01) + std::exp(-0.02);
  EXPECT_NEAR(w[0], 1 / z, 1e-12);
  EXPECT_NEAR(w[1], std::exp(-0.01) / z, 1e-12);
  EXPECT_NEAR(w[2], std::exp(-0.02) / z, 1e-12);
  EXPECT_GT(w[0], w[1]);
  for (double x : ensemble_weights(4, 0)) EXPECT_NEAR(x, 0.25, 1e-12);
  EXPECT_NE(test::error_of([] { ensemble_weights(2, -1); }).find("m must be"), std::string::npos);
}

TEST(TemporalEnsemble, BlendsPositionsJointsGripperAndRotations) {
  EffectorCommand a, b;
  a.tool_pose.translation() = Eigen::Vector3d(0, 0, 0);
  b.tool_pose.translation() = Eigen::Vector3d(1, 2, 4);
  a.tool_pose.linear() = Eigen::AngleAxisd(0.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.tool_pose.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  a.gripper_width = 0.02, b.gripper_width = 0.06;
  a.arm_q = Eigen::Vector2d(0, 1), b.arm_q = Eigen::Vector2d(1, 3);
  a.effector_q = Eigen::Vector2d(0, 0), b.effector_q = Eigen::Vector2d(2, 2);
  a.ik_converged = b.ik_converged = true;
  b.clamped = true;
  const EffectorCommand c = blend_commands({a, b}, {3, 1});  // weights normalised: 0.75, 0.25
  EXPECT_TRUE(c.tool_pose.translation().isApprox(Eigen::Vector3d(0.25, 0.5, 1.0)));
  EXPECT_NEAR(c.gripper_width, 0.03, 1e-12);
  EXPECT_TRUE(c.arm_q.isApprox(Eigen::Vector2d(0.25, 1.5)));
  EXPECT_TRUE(c.effector_q.isApprox(Eigen::Vector2d(0.5, 0.5)));
  EXPECT_TRUE(c.ik_converged);
  EXPECT_TRUE(c.clamped);
  // Equal weights: half way round the axis (the quaternion mean of two rotations about one axis).
  const EffectorCommand h = blend_commands({a, b}, {1, 1});
  const Eigen::AngleAxisd aa(h.tool_pose.rotation());
  EXPECT_NEAR(aa.angle(), 0.2, 1e-9);
  EXPECT_TRUE(aa.axis().isApprox(Eigen::Vector3d::UnitZ(), 1e-9));
  EXPECT_TRUE(h.tool_pose.rotation().isUnitary(1e-9));
}

TEST(TemporalEnsemble, QuaternionsAreSignAlignedNearHalfTurn) {
  // 179 and 181 degrees about z: their quaternions (w >= 0 from the matrices) point to opposite
  // hemispheres; a plain sum would cancel to ~identity, the aligned mean is the half turn.
  EffectorCommand a, b;
  a.tool_pose.linear() = Eigen::AngleAxisd(179.0 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.tool_pose.linear() = Eigen::AngleAxisd(-179.0 * M_PI / 180, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const EffectorCommand c = blend_commands({a, b}, {1, 1});
  const Eigen::Matrix3d half = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(c.tool_pose.rotation().isApprox(half, 1e-9)) << c.tool_pose.rotation();
}

TEST(TemporalEnsemble, RefusesMismatchedInput) {
  EffectorCommand a, b;
  a.arm_q = Eigen::VectorXd::Zero(6);
  EXPECT_NE(test::error_of([&] { blend_commands({a, b}, {1, 1}); }).find("arm_q"), std::string::npos);
  EXPECT_NE(test::error_of([&] { blend_commands({a}, {1, 1}); }).find("2 weights for 1"), std::string::npos);
  EXPECT_NE(test::error_of([&] { blend_commands({}, {}); }).find("no commands"), std::string::npos);
}

// ---- Statistics ----

TEST(ControlStats, PercentilesMergeAndSummary) {
  std::vector<double> v;
  for (int i = 100; i >= 1; --i) v.push_back(i);
  const Percentiles p = percentiles(v);
  EXPECT_EQ(p.n, 100u);
  EXPECT_EQ(p.p50, 50);
  EXPECT_EQ(p.p99, 99);
  EXPECT_EQ(p.max, 100);
  EXPECT_EQ(percentiles({}).n, 0u);
  ControlStats a, b;
  a.rate_hz = 30;
  a.ticks = 10, a.late_chunks = 1, a.held_ticks = 3, a.jitter_ms = {-2.0, 1.0};
  b.ticks = 20, b.late_chunks = 2, b.chunks_predicted = 4, b.jitter_ms = {0.5}, b.inference_ms = {7, 9};
  a.merge(b);
  EXPECT_EQ(a.ticks, 30);
  EXPECT_EQ(a.late_chunks, 3);
  EXPECT_EQ(a.chunks_predicted, 4);
  EXPECT_EQ(a.jitter().max, 2.0);  // of |jitter|
  EXPECT_EQ(a.jitter().n, 3u);
  EXPECT_EQ(a.inference().max, 9);
  EXPECT_DOUBLE_EQ(a.seconds(), 1.0);
  const std::string s = a.summary();
  for (const char* row : {"| ticks | 30 (1.0 s at 30 Hz) |", "| late chunks | 3 |", "| held ticks | 3 |", "abs(jitter) p50 / p99 / max"})
    EXPECT_NE(s.find(row), std::string::npos) << row << " in\n" << s;
}

// ---- ControlLoop ----

ControlLoopOptions fast(InferenceMode mode) {
  ControlLoopOptions o;
  o.rate_hz = 200;
  o.mode = mode;
  return o;
}

TEST(ControlLoop, FastPredictorNeverHoldsAndCountsEverything) {
  FakeRobot robot;
  ControlLoop loop(fake_predictor(10), fast(InferenceMode::Sync));
  const ControlStats s = loop.run(robot, 200);
  EXPECT_EQ(s.ticks, 200);
  ASSERT_EQ(robot.sent.size(), 200u);
  EXPECT_EQ(check_sent(robot.sent), s.held_ticks);
  // A predictor that takes nothing is back within the tick it was asked in (a wide margin for a
  // descheduled worker: a few late ones at most).
  EXPECT_LE(s.late_chunks, 5);
  EXPECT_GE(s.chunks_predicted, 200 / 10);
  EXPECT_EQ(s.inference_ms.size(), static_cast<size_t>(s.chunks_predicted));
  EXPECT_EQ(s.jitter_ms.size(), 199u);
  EXPECT_EQ(s.rate_hz, 200);
  EXPECT_EQ(loop.ticks(), 200);
}

TEST(ControlLoop, LateChunkHoldsTheLastCommandAndDropsItsStaleSteps) {
  FakeRobot robot;
  // 25 ms = 5 ticks at 200 Hz: every sync request leaves the queue dry for ~5 ticks.
  ControlLoop loop(fake_predictor(10, 25), fast(InferenceMode::Sync));
  const ControlStats s = loop.run(robot, 200);
  ASSERT_EQ(robot.sent.size(), 200u);
  const int64_t held = check_sent(robot.sent);  // fresh commands are their own tick's: stale ones dropped
  EXPECT_EQ(held, s.held_ticks);
  EXPECT_GT(s.late_chunks, 0);
  EXPECT_GE(s.held_ticks, s.late_chunks);
  EXPECT_LT(s.late_chunks, s.chunks_predicted);  // the first chunk is predicted before tick 0
  EXPECT_GT(s.dropped_steps, 0);
  // A late chunk arrives d ticks after its request: d - 1 held ticks at least... and its d stale steps dropped.
  EXPECT_GE(s.dropped_steps, s.held_ticks);
}

TEST(ControlLoop, AsyncHasFewerLateChunksThanSyncAtTheSameInferenceCost) {
  // 20-step chunks, 25 ms (5 ticks) per inference; async asks at half a chunk (10 ticks) left.
  auto run = [](InferenceMode mode) {
    FakeRobot robot;
    ControlLoopOptions o = fast(mode);
    o.threshold = 0.5;
    ControlLoop loop(fake_predictor(20), o);
    ControlLoopOptions slow = o;
    slow.inference_delay_ms = 25;  // the artificial slowdown of the real thing
    ControlLoop slowed(fake_predictor(20), slow);
    const ControlStats s = slowed.run(robot, 200);
    EXPECT_EQ(check_sent(robot.sent), s.held_ticks);
    return s;
  };
  const ControlStats sync = run(InferenceMode::Sync), async = run(InferenceMode::Async);
  EXPECT_GE(sync.late_chunks, 3) << sync.summary();
  EXPECT_LT(async.late_chunks, sync.late_chunks) << async.summary() << sync.summary();
  EXPECT_LT(async.held_ticks, sync.held_ticks);
  EXPECT_GE(async.inference().p50, 25.0);  // the delay is part of the latency
  EXPECT_GE(sync.inference().p50, 25.0);
}

TEST(ControlLoop, ExecuteHorizonCutsEachChunk) {
  FakeRobot robot;
  ControlLoopOptions o = fast(InferenceMode::Sync);
  o.execute_horizon = 4;
  ControlLoop loop(fake_predictor(10), o);
  const ControlStats s = loop.run(robot, 100);
  check_sent(robot.sent);
  for (size_t t = 0; t < robot.sent.size(); ++t) {
    const double from = robot.sent[t].effector_q[0];
    EXPECT_LT(robot.sent[t].gripper_width - from, 4) << "tick " << t << " ran step >= 4 of a chunk";
  }
  EXPECT_GE(s.chunks_predicted, 100 / 4);
  // The horizon cannot exceed what the predictor returns.
  FakeRobot r2;
  o.execute_horizon = 20;
  ControlLoop too_long(fake_predictor(10), o);
  EXPECT_NE(test::error_of([&] { too_long.run(r2, 10); }).find("exceeds the chunk's 10 steps"), std::string::npos);
}

TEST(ControlLoop, EnsemblingBlendsOverlappingChunks) {
  FakeRobot robot;
  ControlLoopOptions o = fast(InferenceMode::Async);
  o.threshold = 1.0;  // a new chunk whenever none is in flight: up to 10 predictions per tick
  o.ensemble = true;
  o.ensemble_m = 0.1;
  ControlLoop loop(fake_predictor(10, 1), o);
  const ControlStats s = loop.run(robot, 100);
  EXPECT_EQ(check_sent(robot.sent), s.held_ticks);  // every prediction for tick t is t: so is their blend
  int blended = 0;  // commands whose chunk index is a weighted mean of several
  for (const auto& c : robot.sent) blended += std::abs(c.effector_q[1] - std::round(c.effector_q[1])) > 1e-6;
  EXPECT_GT(blended, 10);
  EXPECT_GT(s.chunks_predicted, 20);
}

TEST(ControlLoop, HistoryHandsTheLatestObservationsOldestFirst) {
  FakeRobot robot;
  ControlLoopOptions o = fast(InferenceMode::Sync);
  o.history = 3;
  std::mutex mu;
  std::vector<std::vector<std::string>> seen;
  std::vector<int64_t> ticks;
  auto fake = fake_predictor(5);
  ControlLoop loop(
      [&](const PredictRequest& r) {
        std::vector<std::string> p;
        for (const auto& obs : r.observations) p.push_back(obs.prompt.at(0));
        {
          std::lock_guard<std::mutex> g(mu);
          seen.push_back(p);
          ticks.push_back(r.tick);
        }
        return fake(r);
      },
      o);
  loop.run(robot, 40);
  ASSERT_GE(seen.size(), 3u);
  EXPECT_EQ(seen[0], (std::vector<std::string>{"0", "0", "0"}));  // the first stands in for the steps before it
  for (size_t i = 1; i < seen.size(); ++i) {
    const int64_t k = ticks[i];
    ASSERT_GE(k, 2);
    EXPECT_EQ(seen[i], (std::vector<std::string>{std::to_string(k - 2), std::to_string(k - 1), std::to_string(k)}));
  }
  EXPECT_EQ(robot.observations, 40);  // once per tick (tick 0's is the first chunk's, before the clock starts)
}

TEST(ControlLoop, PredictorErrorsReachTheControlThread) {
  FakeRobot robot;
  ControlLoop first([](const PredictRequest&) -> std::vector<EffectorCommand> { throw Error("model", "no weights"); },
                    fast(InferenceMode::Async));
  EXPECT_NE(test::error_of([&] { first.run(robot, 10); }).find("no weights"), std::string::npos);
  auto fake = fake_predictor(5);
  ControlLoop later(
      [&](const PredictRequest& r) {
        if (r.index == 2) throw Error("model", "chunk 2 failed");
        return fake(r);
      },
      fast(InferenceMode::Async));
  FakeRobot r2;  // the fake predictor checks the robot's tick: one robot per run
  EXPECT_NE(test::error_of([&] { later.run(r2, 200); }).find("chunk 2 failed"), std::string::npos);
  ControlLoop empty([](const PredictRequest&) { return std::vector<EffectorCommand>{}; }, fast(InferenceMode::Sync));
  EXPECT_NE(test::error_of([&] { empty.run(robot, 10); }).find("empty chunk"), std::string::npos);
  // The loop is usable again after an error.
  FakeRobot fresh;
  ControlLoop again(fake_predictor(5), fast(InferenceMode::Sync));
  EXPECT_NE(test::error_of([&] { ControlLoop bad(fake_predictor(5), [] { auto o = fast(InferenceMode::Sync); o.threshold = 2; return o; }()); })
                .find("threshold"),
            std::string::npos);
  EXPECT_EQ(again.run(fresh, 20).ticks, 20);
  FakeRobot fresh2;
  EXPECT_EQ(again.run(fresh2, 20).ticks, 20);  // a second run starts at tick 0 again
  EXPECT_EQ(check_sent(fresh2.sent), again.stats().held_ticks);
}

TEST(ControlLoop, RefusesBadOptions) {
  auto with = [](auto edit) {
    ControlLoopOptions o;
    edit(o);
    return test::error_of([&] { ControlLoop l(fake_predictor(5), o); });
  };
  EXPECT_NE(with([](ControlLoopOptions& o) { o.rate_hz = 0; }).find("rate_hz"), std::string::npos);
  EXPECT_NE(with([](ControlLoopOptions& o) { o.threshold = -0.1; }).find("threshold"), std::string::npos);
  EXPECT_NE(with([](ControlLoopOptions& o) { o.history = 0; }).find("history"), std::string::npos);
  EXPECT_NE(with([](ControlLoopOptions& o) { o.inference_delay_ms = -1; }).find("inference_delay_ms"), std::string::npos);
  EXPECT_NE(with([](ControlLoopOptions& o) { o.execute_horizon = -1; }).find("execute_horizon"), std::string::npos);
  EXPECT_NE(test::error_of([] { ControlLoop l(Predictor{}, {}); }).find("no predictor"), std::string::npos);
}

TEST(ControlLoop, StopEndsARunFromAnotherThread) {
  FakeRobot robot;
  ControlLoop loop(fake_predictor(10), fast(InferenceMode::Async));
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    loop.stop();
  });
  const ControlStats s = loop.run(robot);  // no tick limit: only stop() ends it
  stopper.join();
  EXPECT_GT(s.ticks, 0);
  EXPECT_EQ(static_cast<size_t>(s.ticks), robot.sent.size());
}

TEST(ControlLoop, StepwiseTicksLetTheCallerSend) {
  FakeRobot robot;
  ControlLoop loop(fake_predictor(8), fast(InferenceMode::Async));
  loop.start(robot, 7);
  for (int i = 0; i < 30; ++i) robot.send(loop.tick(robot));
  const ControlStats s = loop.finish();
  EXPECT_EQ(s.ticks, 30);
  EXPECT_FALSE(loop.in_flight());
  EXPECT_EQ(check_sent(robot.sent), s.held_ticks);
}

}  // namespace
}  // namespace vtla
