// pick_place_gripper: the task file, the environment's contract (observations, errors), a seeded
// expert episode that succeeds, and `vtla datagen demos` end to end (docs/tasks.md).
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "build_registry.hpp"
#include "error_of.hpp"
#include "vtla/tasks/task.hpp"
#include "vtla/tasks/pick_place.hpp"
#include "vtla/core/registry.hpp"

namespace vtla::tasks {
namespace {

const std::string kTask = std::string(VTLA_SOURCE_DIR) + "/configs/tasks/pick_place_gripper.yaml";
const std::string kVtla = std::string(VTLA_BINARY_DIR) + "/bin/vtla";

using test::registry;

TEST(PickPlaceTask, TaskFile) {
  const TaskConfig t = TaskConfig::load(kTask);
  EXPECT_EQ(t.name, "pick_place_gripper");
  EXPECT_EQ(t.max_steps, 1500);
  EXPECT_DOUBLE_EQ(t.control_hz, 30.0);
  EXPECT_EQ(t.object_names(false), (std::vector<std::string>{"can", "coffee_bottle", "gum_tin", "milk_carton"}));
  EXPECT_EQ(t.object_names(true), (std::vector<std::string>{"plastic_bottle", "square_bottle"}));
  const std::string e = test::error_of([&] { t.object("teapot"); });
  EXPECT_NE(e.find("teapot"), std::string::npos) << e;
  EXPECT_NE(e.find("milk_carton"), std::string::npos) << e;
  const auto plan = plan_episodes(t, {"can", "gum_tin"}, 5, 7);
  EXPECT_EQ(plan[3].object, "gum_tin");
  EXPECT_EQ(plan[3].cell, 1);
  EXPECT_EQ(plan_episodes(t, {"can"}, 2, 7)[1].seed, plan[1].seed);  // seeds depend on (seed, i) only
  EXPECT_NE(plan[0].seed, plan[1].seed);
}

TEST(PickPlaceTask, ObservationsAndVariation) {
  const TaskConfig t = TaskConfig::load(kTask);
  PickPlaceEnv env(t, make_effector(t, registry()), false);
  env.reset("can", 3, 0);
  const TaskObservation o = env.observe();
  EXPECT_EQ(o.prompt, "pick up the can and move it to the plate");
  EXPECT_EQ(o.state.size(), 10);
  ASSERT_EQ(o.tactile.pads.size(), 2u);
  EXPECT_EQ(o.tactile.pads[0].size(), 54u);
  EXPECT_NEAR(env.gripper_width(), 0.085, 2e-3);  // starts open
  const double m3 = env.object_mass(), f3 = env.object_friction();
  EXPECT_GE(m3, 0.15);
  EXPECT_LE(m3, 0.45);
  env.reset("can", 4, 0);
  EXPECT_NE(env.object_mass(), m3);  // the seed varies mass and friction
  EXPECT_NE(env.object_friction(), f3);
  // A wrong-width action is an error naming both shapes.
  const std::string e = test::error_of([&] { env.step(Eigen::VectorXd::Zero(9)); });
  EXPECT_NE(e.find("[9]"), std::string::npos) << e;
  EXPECT_NE(e.find("[10]"), std::string::npos) << e;
  // A NaN action (a diverged policy) ends the episode as a failure naming the column.
  Eigen::VectorXd a = Eigen::VectorXd::Zero(10);
  a[1] = std::nan("");
  env.step(a);
  EXPECT_TRUE(env.done());
  EXPECT_FALSE(env.success());
  EXPECT_NE(env.failure().find("'dy'"), std::string::npos) << env.failure();
}

TEST(PickPlaceTask, ExpertSucceedsForAFixedSeed) {
  const TaskConfig t = TaskConfig::load(kTask);
  PickPlaceEnv env(t, make_effector(t, registry()), false);
  const eval::EpisodeMetrics m = run_expert_episode(env, "can", 11, 4, {true, 11, 3});
  EXPECT_TRUE(m.success) << m.failure;
  EXPECT_GT(m.completion_steps, 50);
  EXPECT_LT(m.completion_steps, 1500);
  EXPECT_GT(m.max_gripper_width, 0.08);
  EXPECT_GT(m.gripper_smoothness, 0.0);
  EXPECT_TRUE(std::isfinite(m.eef_smoothness));
}

TEST(PickPlaceTask, DatagenDemosReadBack) {
  const auto dir = std::filesystem::temp_directory_path() / ("vtla_demos_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "demos.h5").string();
  const std::string cmd = kVtla + " datagen demos --task " + kTask + " --n 2 --seed 5 --quiet --out " + out;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EpisodeReader r(out);
  ASSERT_EQ(r.demos().size(), 2u);
  const Episode ep = r.read(r.demos()[1]);
  EXPECT_EQ(ep.attrs.task, "pick_place_gripper");
  EXPECT_EQ(ep.attrs.object, "coffee_bottle");
  EXPECT_EQ(ep.attrs.prompt, "pick up the coffee bottle and move it to the plate");
  EXPECT_TRUE(ep.attrs.success);
  EXPECT_DOUBLE_EQ(ep.attrs.fps, 30.0);
  const int64_t T = ep.length();
  EXPECT_GT(T, 50);
  EXPECT_EQ(ep.actions.shape, (std::vector<int64_t>{T, 10}));
  EXPECT_EQ(ep.state.shape, (std::vector<int64_t>{T, 10}));
  EXPECT_EQ(ep.tactile.at("gripper").shape, (std::vector<int64_t>{T, 108, 3}));
  EXPECT_EQ(ep.base_rgb.shape, (std::vector<int64_t>{T, 64, 64, 3}));
  EXPECT_EQ(ep.wrist_rgb.shape, (std::vector<int64_t>{T, 64, 64, 3}));
  // The grasp shows in the tactile record: some step presses on both pads (54 taxels each) with
  // more than 1 N.
  const std::vector<float>& f = ep.tactile.at("gripper").data;
  double both = 0;
  for (int64_t t = 0; t < T; ++t) {
    double pad[2] = {0, 0};
    for (int k = 0; k < 108; ++k) pad[k / 54] += f[static_cast<size_t>((t * 108 + k) * 3 + 2)];
    both = std::max(both, std::min(pad[0], pad[1]));
  }
  EXPECT_GT(both, 1.0);
  std::filesystem::remove_all(dir);
}

TEST(PickPlaceTask, DatagenDemosWithActionNoise) {
  // One demonstration without cameras, with and without --action-noise: the noisy file names the
  // noise in /data@env and holds a successful demonstration (the labels' cleanliness is
  // ActionNoise's unit test); out-of-range noise is refused before anything is written.
  const auto dir = std::filesystem::temp_directory_path() / ("vtla_demos_noise_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  auto make = [&](const std::string& name, const std::string& extra) {
    const std::string out = (dir / name).string();
    const std::string cmd = kVtla + " datagen demos --task " + kTask + " --n 1 --seed 5 --no-render --quiet --out " + out + extra;
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
    return out;
  };
  EpisodeReader clean(make("clean.h5", "")), noisy(make("noisy.h5", " --action-noise 0.004 --noise-steps 8"));
  EXPECT_EQ(clean.env().find("noise"), std::string::npos) << clean.env();
  EXPECT_NE(noisy.env().find("action noise 0.004 m over 8 steps"), std::string::npos) << noisy.env();
  ASSERT_EQ(noisy.demos().size(), 1u);
  EXPECT_TRUE(noisy.attrs(noisy.demos()[0]).success);
  EXPECT_GT(noisy.length(noisy.demos()[0]), 50);
  // Out of range is refused by the command.
  const std::string bad = kVtla + " datagen demos --task " + kTask + " --n 1 --no-render --quiet --action-noise -1 --out " +
                          (dir / "bad.h5").string() + " 2>/dev/null";
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.h5"));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace vtla::tasks
