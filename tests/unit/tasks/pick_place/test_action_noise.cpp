// DART-style action noise (vtla/tasks/action_noise.hpp) on pick_place_gripper: the recorded
// action stays the controller's clean one, the executed command carries an Ornstein-Uhlenbeck
// offset of the configured size and correlation, seeded per episode; bad options are errors.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "build_registry.hpp"
#include "error_of.hpp"
#include "vtla/tasks/action_noise.hpp"
#include "vtla/tasks/pick_place.hpp"

namespace vtla::tasks {
namespace {

const std::string kTask = std::string(VTLA_SOURCE_DIR) + "/configs/tasks/pick_place_gripper.yaml";

// Holds the tool where it is: a zero translation, the identity rotation, the gripper open.
class HoldStill : public Controller {
 public:
  void reset(TaskEnv&, uint64_t) override { ++resets; }
  ControlStep act(TaskEnv&) override {
    Eigen::VectorXd a = Eigen::VectorXd::Zero(10);
    a[3] = 1.0;  // r6d: the first two columns of the identity
    a[7] = 1.0;
    a[9] = 0.085;
    return {a, std::nullopt};
  }
  int resets = 0;
};

// The offsets a noisy HoldStill commands over `n` steps of one episode (the state does not move:
// act() is called without stepping, so every command is decoded against the same pose).
std::vector<Eigen::Vector3d> offsets(PickPlaceEnv& env, uint64_t seed, ActionNoise noise, int n) {
  auto c = with_action_noise(std::make_unique<HoldStill>(), noise);
  env.reset("can", seed, 0);
  c->reset(env, seed);
  const Eigen::Vector3d tcp = env.tcp_pose().translation();
  std::vector<Eigen::Vector3d> out;
  for (int i = 0; i < n; ++i) {
    const ControlStep s = c->act(env);
    EXPECT_EQ(s.action[0], 0.0);  // the label is the clean action
    EXPECT_EQ(s.action[9], 0.085);
    if (!s.command) {
      ADD_FAILURE() << "no perturbed command at step " << i;
      break;
    }
    out.push_back(s.command->target_pose.translation() - tcp);
  }
  return out;
}

TEST(ActionNoise, ExecutesAnOrnsteinUhlenbeckOffsetAndRecordsTheCleanAction) {
  const TaskConfig t = TaskConfig::load(kTask);
  PickPlaceEnv env(t, make_effector(t, test::registry()), false);
  const ActionNoise noise{0.005, 10.0};
  const std::vector<Eigen::Vector3d> o = offsets(env, 7, noise, 6000);
  ASSERT_EQ(o.size(), 6000u);
  // Per axis: zero mean, the configured stationary std and lag-1 correlation exp(-1/10) = 0.905.
  // 6000 steps are ~600 independent draws at this correlation: std within 15 %, correlation 0.03.
  for (int k = 0; k < 3; ++k) {
    double mean = 0, var = 0, lag = 0;
    for (const auto& v : o) mean += v[k];
    mean /= static_cast<double>(o.size());
    for (size_t i = 0; i < o.size(); ++i) {
      var += (o[i][k] - mean) * (o[i][k] - mean);
      if (i > 0) lag += (o[i][k] - mean) * (o[i - 1][k] - mean);
    }
    const double sd = std::sqrt(var / static_cast<double>(o.size()));
    EXPECT_NEAR(sd, 0.005, 0.15 * 0.005) << "axis " << k;
    EXPECT_NEAR(lag / var, std::exp(-0.1), 0.03) << "axis " << k;
    EXPECT_LT(std::abs(mean), 0.0025) << "axis " << k;
  }
  // Seeded by the episode: the same seed repeats the offsets, another does not.
  const std::vector<Eigen::Vector3d> again = offsets(env, 7, noise, 50), other = offsets(env, 8, noise, 50);
  ASSERT_EQ(again.size(), 50u);
  ASSERT_EQ(other.size(), 50u);
  for (int i = 0; i < 50; ++i) EXPECT_EQ(again[static_cast<size_t>(i)], o[static_cast<size_t>(i)]) << "step " << i;
  EXPECT_NE(other[0], o[0]);
}

TEST(ActionNoise, ZeroStdLeavesTheControllerAlone) {
  const TaskConfig t = TaskConfig::load(kTask);
  PickPlaceEnv env(t, make_effector(t, test::registry()), false);
  auto inner = std::make_unique<HoldStill>();
  HoldStill* raw = inner.get();
  auto c = with_action_noise(std::move(inner), ActionNoise{0.0, 10.0});
  env.reset("can", 1, 0);
  c->reset(env, 1);
  EXPECT_EQ(raw->resets, 1);
  EXPECT_FALSE(c->act(env).command.has_value());
}

TEST(ActionNoise, ANoisyExpertStillSucceeds) {
  // 3 mm of drift is well inside the gripper's 19 mm of clearance on the can.
  const TaskConfig t = TaskConfig::load(kTask);
  PickPlaceEnv env(t, make_effector(t, test::registry()), false);
  auto c = with_action_noise(make_expert({true, 0, 3}), ActionNoise{0.003, 10.0});
  Episode ep;
  const eval::EpisodeMetrics m = run_episode(env, *c, "can", 11, 4, &ep);
  EXPECT_TRUE(m.success) << m.failure;
  ASSERT_GT(ep.length(), 50);
}

TEST(ActionNoise, BadOptionsAreErrors) {
  auto make = [](ActionNoise n) { return with_action_noise(std::make_unique<HoldStill>(), n); };
  std::string e = test::error_of([&] { make({-0.001, 10.0}); });
  EXPECT_NE(e.find("position_std"), std::string::npos) << e;
  e = test::error_of([&] { make({0.001, 0.5}); });
  EXPECT_NE(e.find("correlation_steps"), std::string::npos) << e;
  e = test::error_of([&] { make({std::nan(""), 10.0}); });
  EXPECT_NE(e.find("position_std"), std::string::npos) << e;
  e = test::error_of([&] { with_action_noise(nullptr, ActionNoise{}); });
  EXPECT_NE(e.find("no controller"), std::string::npos) << e;
}

}  // namespace
}  // namespace vtla::tasks
