// pick_place_soft: the task file, the composite soft body (particle count, resting on the table,
// deforming under the grip), a seeded expert episode that succeeds, and soft: errors that name
// the key (docs/tasks.md, "pick_place_soft").
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "build_registry.hpp"
#include "error_of.hpp"
#include "vtla/tasks/task.hpp"
#include "vtla/tasks/pick_place_soft.hpp"
#include "vtla/core/registry.hpp"

namespace vtla::tasks {
namespace {

const std::string kTask = std::string(VTLA_SOURCE_DIR) + "/configs/tasks/pick_place_soft.yaml";
const std::string kVtla = std::string(VTLA_BINARY_DIR) + "/bin/vtla";

using test::registry;

const TaskConfig& task() {
  static const TaskConfig t = TaskConfig::load(kTask);
  return t;
}

TEST(PickPlaceSoftTask, TaskFile) {
  const TaskConfig& t = task();
  EXPECT_EQ(t.name, "pick_place_soft");
  EXPECT_EQ(t.kind, "pick_place_soft");
  EXPECT_EQ(t.max_steps, 1500);
  EXPECT_TRUE(t.object_names(false).empty());  // both held out of demonstrations
  EXPECT_EQ(t.object_names(true), (std::vector<std::string>{"sponge", "towel"}));
  const SoftBodySpec s = SoftBodySpec::parse(t.object("sponge"));
  EXPECT_EQ(s.count, (std::array<int, 3>{5, 4, 3}));
  EXPECT_NEAR(s.spacing, 0.02, 1e-9);
  EXPECT_EQ(s.particles(), 5 * 4 * 3 - 3 * 2 * 1);  // the shell only
  EXPECT_EQ(SoftBodySpec::parse(t.object("towel")).particles(), 6 * 4 * 2);  // every particle is on the shell
}

TEST(PickPlaceSoftTask, CompositeCompilesAndRests) {
  const TaskConfig& t = task();
  auto env = make_env(t, make_effector(t, registry()), false);
  auto* soft = dynamic_cast<SoftPickPlaceEnv*>(env.get());
  ASSERT_NE(soft, nullptr);
  soft->reset("sponge", 3, 0);
  EXPECT_EQ(soft->particle_count(), soft->soft().particles());
  EXPECT_EQ(soft->observe().prompt, "pick up the sponge and move it to the plate");
  // At rest on the table (sagging a little under its weight), about its configured size.
  EXPECT_NEAR(soft->object_bottom(), 0.0, 0.003);
  EXPECT_NEAR(soft->object_extent(Eigen::Vector3d::UnitZ()), 0.040, 0.004);
  const double yaw = soft->object_long_axis_yaw();
  EXPECT_NEAR(soft->object_extent(Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0)), 0.080, 0.004);
  EXPECT_NEAR(soft->object_extent(Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0)), 0.060, 0.004);
  const std::array<double, 2> xy = t.grid_xy(0);
  EXPECT_NEAR(soft->object_centroid().x(), xy[0], 0.003);
  EXPECT_NEAR(soft->object_centroid().y(), xy[1], 0.003);
  EXPECT_LT(soft->object_velocity().norm(), 0.05);
  // The seed varies mass, friction and stiffness within the ranges.
  const double m3 = soft->object_mass(), k3 = soft->object_stiffness();
  EXPECT_GE(m3, 0.04);
  EXPECT_LE(m3, 0.12);
  EXPECT_GE(k3, 40.0);
  EXPECT_LE(k3, 120.0);
  soft->reset("sponge", 4, 0);
  EXPECT_NE(soft->object_mass(), m3);
  EXPECT_NE(soft->object_stiffness(), k3);
  soft->reset("towel", 4, 2);
  EXPECT_EQ(soft->particle_count(), 48);
}

// The expert closes on the sponge until its pads feel the target force: by then the sponge is
// squeezed between the pads, its extent along the fingers' axis there shorter than at rest.
TEST(PickPlaceSoftTask, DeformsUnderTheGrip) {
  const TaskConfig& t = task();
  SoftPickPlaceEnv env(t, make_effector(t, registry()), false);
  env.reset("sponge", 21, 4);
  PickPlaceExpert expert(env, {true, 21, 3});
  // The surface between the pads: particles within 12 mm of the line through the TCP along the
  // fingers' axis (a pad is 20 mm wide, the particles 20 mm apart).
  auto between_pads = [&] { return env.object_extent_near(env.tcp_pose().linear().col(1), env.tcp_pose().translation(), 0.012); };
  double rest = -1;
  bool lifted = false;
  while (!env.done()) {
    const Eigen::VectorXd a = expert.act(env);
    if (expert.phase() == "close" && rest < 0) rest = between_pads();
    if (expert.phase() == "lift") {
      lifted = true;
      break;
    }
    env.step(a);
  }
  ASSERT_TRUE(lifted) << "the expert never finished closing; failure: " << env.failure();
  EXPECT_NEAR(rest, 0.060, 0.004);  // the sponge's narrow side
  const std::array<double, 2> f = env.pad_normal_forces();
  EXPECT_GT(f[0], 2.0);
  EXPECT_GT(f[1], 2.0);
  EXPECT_TRUE(env.object_touches_pads());
  const double squeezed = between_pads();
  EXPECT_LT(squeezed, rest - 0.004) << "rest " << rest << " m, squeezed " << squeezed << " m";
  // The fingers are closer together than the sponge was wide: it gave way under them.
  EXPECT_LT(env.gripper_width(), rest - 0.004);
}

TEST(PickPlaceSoftTask, ExpertSucceedsForAFixedSeed) {
  const TaskConfig& t = task();
  SoftPickPlaceEnv env(t, make_effector(t, registry()), false);
  for (const char* object : {"sponge", "towel"}) {
    const eval::EpisodeMetrics m = run_expert_episode(env, object, 11, 4, {true, 11, 3});
    EXPECT_TRUE(m.success) << object << ": " << m.failure;
    EXPECT_GT(m.completion_steps, 50) << object;
    EXPECT_LT(m.completion_steps, 1500) << object;
    EXPECT_GT(m.max_gripper_width, 0.08) << object;
    EXPECT_TRUE(env.object_on_plate()) << object;
    EXPECT_FALSE(env.object_touches_pads()) << object;
  }
}

// Both objects are unseen: demonstrations need --objects (an error naming the task otherwise);
// with it, the episode file reads back.
TEST(PickPlaceSoftTask, DatagenDemosNeedObjects) {
  const auto dir = std::filesystem::temp_directory_path() / ("vtla_soft_demos_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "demos.h5").string();
  const std::string log = (dir / "log.txt").string();
  const std::string bad = kVtla + " datagen demos --task " + kTask + " --n 1 --quiet --no-render --out " + out + " 2> " + log;
  EXPECT_NE(std::system(bad.c_str()), 0);
  EXPECT_FALSE(std::filesystem::exists(out));
  const std::string cmd = kVtla + " datagen demos --task " + kTask + " --objects towel --n 1 --seed 2 --quiet --no-render --out " + out;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EpisodeReader r(out);
  ASSERT_EQ(r.demos().size(), 1u);
  const Episode ep = r.read(r.demos()[0]);
  EXPECT_EQ(ep.attrs.task, "pick_place_soft");
  EXPECT_EQ(ep.attrs.object, "towel");
  EXPECT_TRUE(ep.attrs.success);
  EXPECT_EQ(ep.tactile.at("gripper").shape, (std::vector<int64_t>{ep.length(), 108, 3}));
  std::filesystem::remove_all(dir);
}

// Bad soft: blocks are errors at the block naming the key.
TEST(PickPlaceSoftTask, BadSoftParametersNameTheKey) {
  auto spec = [](const std::string& soft) {
    ObjectSpec o;
    o.name = "blob";
    o.shape = "soft_box";
    o.size = {0.09, 0.06, 0.045};
    o.node = parse_yaml("{name: blob, shape: soft_box" + (soft.empty() ? std::string() : ", soft: " + soft) + "}", "blob.yaml");
    return SoftBodySpec::parse(o);
  };
  EXPECT_EQ(spec("{count: [7, 5, 4]}").particles(), 110);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"", "soft:"},
      {"{count: [7, 5]}", "soft.count"},
      {"{count: [1, 5, 4]}", "soft.count"},
      {"{count: [7, 4, 4]}", "soft.count"},  // 60 mm / 3 != 90 mm / 6: does not fit the size
      {"{count: [7, 5, 4], particle_radius: 0.01}", "soft.particle_radius"},
      {"{count: [7, 5, 4], stiffness: [50]}", "soft.stiffness"},
      {"{count: [7, 5, 4], stiffness: [80, 40]}", "soft.stiffness"},
      {"{count: [7, 5, 4], damping: -1}", "soft.damping"},
      {"{count: [7, 5, 4], stifness: [40, 80]}", "soft.stifness"},
  };
  for (const auto& [soft, key] : bad) {
    const std::string e = test::error_of([&] { spec(soft); });
    EXPECT_NE(e.find(key), std::string::npos) << soft << " -> " << e;
    EXPECT_NE(e.find("blob"), std::string::npos) << soft << " -> " << e;
  }
  // A rigid shape in a soft task is an error naming the object and the shape.
  TaskConfig t = task();
  t.objects[0].shape = "box";
  const std::string e = test::error_of([&] { SoftPickPlaceEnv env(t, make_effector(t, registry()), false); });
  EXPECT_NE(e.find("soft_box"), std::string::npos) << e;
  EXPECT_NE(e.find("sponge"), std::string::npos) << e;
}

}  // namespace
}  // namespace vtla::tasks
