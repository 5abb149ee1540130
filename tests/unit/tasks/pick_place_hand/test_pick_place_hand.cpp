// pick_place_hand: the task file, the environment's contract (25-D actions and state, 11 pads,
// errors), and a seeded scripted-expert episode that succeeds and records under the task's
// tactile group (docs/tasks.md, "pick_place_hand").
#include <gtest/gtest.h>

#include <cmath>

#include "build_registry.hpp"
#include "error_of.hpp"
#include "vtla/tasks/task.hpp"
#include "vtla/tasks/pick_place_hand.hpp"
#include "vtla/core/registry.hpp"

namespace vtla::tasks {
namespace {

const std::string kTask = std::string(VTLA_SOURCE_DIR) + "/configs/tasks/pick_place_hand.yaml";

using test::registry;

TEST(PickPlaceHandTask, TaskFile) {
  const TaskConfig t = TaskConfig::load(kTask);
  EXPECT_EQ(t.name, "pick_place_hand");
  EXPECT_EQ(t.kind, "pick_place_hand");
  EXPECT_EQ(t.tactile_group, "hand");
  EXPECT_EQ(t.max_steps, 1500);
  EXPECT_DOUBLE_EQ(t.control_hz, 30.0);
  EXPECT_EQ(t.object_names(false), (std::vector<std::string>{"coffee_bottle", "milk_carton"}));
  EXPECT_EQ(t.object_names(true), (std::vector<std::string>{"plastic_bottle", "square_bottle"}));
  EXPECT_EQ(t.effector.at("type").as_string(), "end_effector.dexterous_hand");
}

TEST(PickPlaceHandTask, ObservationsAndErrors) {
  const TaskConfig t = TaskConfig::load(kTask);
  const auto env = make_env(t, make_effector(t, registry()), false);
  auto* hand = dynamic_cast<PickPlaceHandEnv*>(env.get());
  ASSERT_NE(hand, nullptr);
  EXPECT_EQ(env->effector().action_space().dim, 25);
  env->reset("milk_carton", 3, 2);
  const TaskObservation o = env->observe();
  EXPECT_EQ(o.prompt, "pick up the milk carton and move it to the plate");
  EXPECT_EQ(o.state.size(), 25);
  ASSERT_EQ(o.tactile.pads.size(), 11u);
  EXPECT_EQ(o.tactile.pads[0].size(), 35u);    // index fingertip 7 x 5
  EXPECT_EQ(o.tactile.pads[10].size(), 168u);  // palm_lower 7 x 24
  EXPECT_GT(env->gripper_width(), 0.15);       // open: thumb tip far from the index tip
  EXPECT_FALSE(hand->object_touches_hand());
  const double m3 = hand->object_mass(), f3 = hand->object_friction();
  EXPECT_GE(m3, 0.15);
  EXPECT_LE(m3, 0.50);
  env->reset("milk_carton", 4, 2);
  EXPECT_NE(hand->object_mass(), m3);  // the seed varies mass and friction
  EXPECT_NE(hand->object_friction(), f3);
  // A gripper-width action is an error naming both shapes.
  const std::string e = test::error_of([&] { env->step(Eigen::VectorXd::Zero(10)); });
  EXPECT_NE(e.find("[10]"), std::string::npos) << e;
  EXPECT_NE(e.find("[25]"), std::string::npos) << e;
  // A NaN hand joint ends the episode as a recorded failure, never an abort.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(25);
  a[12] = std::nan("");
  env->step(a);
  EXPECT_TRUE(env->done());
  EXPECT_FALSE(env->success());
  EXPECT_FALSE(env->failure().empty());
}

TEST(PickPlaceHandTask, ExpertSucceedsForAFixedSeed) {
  const TaskConfig t = TaskConfig::load(kTask);
  const auto env = make_env(t, make_effector(t, registry()), false);
  Episode ep;
  const auto expert = make_expert({/*touch=*/true, 0, 3});
  const eval::EpisodeMetrics m = run_episode(*env, *expert, "coffee_bottle", 11, 4, &ep);
  EXPECT_TRUE(m.success) << m.failure;
  EXPECT_GT(m.completion_steps, 100);
  EXPECT_LT(m.completion_steps, 1500);
  EXPECT_TRUE(std::isfinite(m.eef_smoothness));
  EXPECT_GT(m.max_gripper_width, 0.15);
  // Recorded under the task's tactile group, 25-D actions and state.
  const int64_t T = static_cast<int64_t>(ep.actions.shape.at(0));
  EXPECT_EQ(ep.actions.shape, (std::vector<int64_t>{T, 25}));
  EXPECT_EQ(ep.state.shape, (std::vector<int64_t>{T, 25}));
  ASSERT_EQ(ep.tactile.count("hand"), 1u);
  EXPECT_EQ(ep.tactile.at("hand").shape, (std::vector<int64_t>{T, 824, 3}));
  // The grasp shows in the tactile record: some taxel is pressed.
  float peak = 0;
  for (size_t i = 2; i < ep.tactile.at("hand").data.size(); i += 3) peak = std::max(peak, ep.tactile.at("hand").data[i]);
  EXPECT_GT(peak, 0.05f);
}

}  // namespace
}  // namespace vtla::tasks
