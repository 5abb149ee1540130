// The task framework: the one table of kinds (make_env, make_expert, errors, task files), the
// decoded-command step (equal to decoding the action in the environment, and checked), and
// observations computed once per control step.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "build_registry.hpp"
#include "error_of.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/tasks/pick_place.hpp"
#include "vtla/tasks/task.hpp"

namespace vtla::tasks {
namespace {

namespace fs = std::filesystem;

const std::string kTasks = std::string(VTLA_SOURCE_DIR) + "/configs/tasks";

using test::registry;

TEST(TaskFramework, EveryShippedTaskFileHasAKindOfTheTable) {
  std::set<std::string> table, used;
  for (const TaskKind& k : task_kinds()) {
    EXPECT_TRUE(table.insert(k.name).second) << "duplicate kind " << k.name;
    EXPECT_NE(k.summary, "");
    EXPECT_TRUE(k.make_env && k.make_expert) << k.name;
  }
  for (const auto& e : fs::directory_iterator(kTasks))
    if (e.path().extension() == ".yaml") used.insert(TaskConfig::load(e.path().string()).kind);
  EXPECT_EQ(used, table) << "every kind has a shipped task and every shipped task a kind";
}

TEST(TaskFramework, UnknownKindNamesTheFileAndEveryKind) {
  const fs::path dir = fs::temp_directory_path() / ("vtla_kinds_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ifstream in(kTasks + "/pick_place_gripper.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string from = "kind: pick_place ";
  ASSERT_NE(text.find(from), std::string::npos);
  text.replace(text.find(from), from.size(), "kind: pick_and_juggle ");
  // The task file names its robot and layout relative to itself: keep them reachable.
  for (const std::string key : {"robot: ", "tactile_layout: ", "urdf: "}) {
    size_t at = 0;
    while ((at = text.find(key, at)) != std::string::npos) {
      at += key.size();
      text.insert(at, kTasks + "/");
    }
  }
  const std::string path = (dir / "juggle.yaml").string();
  std::ofstream(path) << text;
  const std::string e = test::error_of([&] { TaskConfig::load(path); });
  EXPECT_NE(e.find("juggle.yaml:"), std::string::npos) << e;  // file:line of the kind key
  EXPECT_NE(e.find("pick_and_juggle"), std::string::npos) << e;
  for (const TaskKind& k : task_kinds()) EXPECT_NE(e.find(k.name), std::string::npos) << k.name << ": " << e;
  fs::remove_all(dir);
}

// Numbers a task file gives are range-checked before use: an int past 2^31 is not narrowed into
// range (nx: 4294967297 once read as 1), the grid cannot overflow grid_cells(), and positions are
// finite (tests/fuzz/regressions/task/ holds the files).
TEST(TaskFramework, NumbersOutOfRangeAreRefusedNamingTheKey) {
  const fs::path dir = fs::temp_directory_path() / ("vtla_task_ranges_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ifstream in(kTasks + "/pick_place_gripper.yaml");
  const std::string shipped((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto load_with = [&](const std::string& from, const std::string& to) {
    std::string text = shipped;
    EXPECT_NE(text.find(from), std::string::npos) << from;
    if (text.find(from) != std::string::npos) text.replace(text.find(from), from.size(), to);
    for (const std::string key : {"robot: ", "tactile_layout: ", "urdf: "})
      for (size_t at = 0; (at = text.find(key, at)) != std::string::npos;) text.insert(at += key.size(), kTasks + "/");
    const std::string path = (dir / "ranges.yaml").string();
    std::ofstream(path) << text;
    return test::error_of([&] { TaskConfig::load(path); });
  };
  struct Case { const char* from; const char* to; const char* expect; };
  for (const Case& c : std::initializer_list<Case>{
           {"nx: 3, ny: 3", "nx: 4294967297, ny: 3", "nx must be in [1, 1000], got 4294967297"},
           {"nx: 3, ny: 3", "nx: 100000, ny: 100000", "nx must be in [1, 1000]"},
           {"x: [0.40, 0.50]", "x: [-1.0e308, 1.0e308]", "grid.x must be finite and within 10 m"},
           {"xy: [0.45, 0.20]", "xy: [.nan, 0.2]", "plate.xy must be finite"},
           {"{width: 64, height: 64}", "{width: -64, height: 64}", "width must be in [1, 4096], got -64"},
           {"max_steps: 1500", "max_steps: 2147483648", "max_steps must be in [1, 10000000]"},
           {"control_hz: 30", "control_hz: .inf", "control_hz must be in (0, 10000]"}}) {
    const std::string e = load_with(c.from, c.to);
    EXPECT_NE(e.find("ranges.yaml"), std::string::npos) << e;
    EXPECT_NE(e.find(c.expect), std::string::npos) << c.to << ": " << e;
  }
  fs::remove_all(dir);
}

TEST(TaskFramework, ExpertOfAnotherKindIsAnError) {
  const TaskConfig t = TaskConfig::load(kTasks + "/pick_place_gripper.yaml");
  PickPlaceEnv env(t, make_effector(t, registry()), false);
  env.reset("can", 1, 0);
  const std::string e = test::error_of([&] { task_kind("peg_insertion", "test").make_expert(env, {}); });
  EXPECT_NE(e.find("peg_insertion expert"), std::string::npos) << e;
  EXPECT_NE(e.find("of kind pick_place"), std::string::npos) << e;
}

// An action stepped by the environment and the same action decoded by the effector beforehand
// and stepped as a command reach the same state, bit for bit.
TEST(TaskFramework, CommandStepEqualsActionStep) {
  const TaskConfig t = TaskConfig::load(kTasks + "/pick_place_gripper.yaml");
  const auto eef = make_effector(t, registry());
  PickPlaceEnv a(t, eef, false), b(t, eef, false);
  a.reset("can", 4, 2);
  b.reset("can", 4, 2);
  const auto expert = make_expert({true, 4, 3});
  expert->reset(a, 4);
  for (int i = 0; i < 40; ++i) {
    const Eigen::VectorXd action = expert->act(a).action;
    const EffectorCommand cmd = b.effector().decode(action.transpose(), b.robot_state())[0];
    a.step(action);
    b.step(cmd);
  }
  EXPECT_EQ(a.steps(), b.steps());
  EXPECT_TRUE(a.robot_state().arm_q == b.robot_state().arm_q);
  EXPECT_TRUE(a.robot_state().effector_q == b.robot_state().effector_q);
  EXPECT_TRUE(a.object_pose().matrix() == b.object_pose().matrix());
}

TEST(TaskFramework, CommandOfTheWrongWidthIsAnError) {
  const TaskConfig t = TaskConfig::load(kTasks + "/pick_place_gripper.yaml");
  PickPlaceEnv env(t, make_effector(t, registry()), false);
  env.reset("can", 1, 0);
  EffectorCommand cmd;
  cmd.arm_q = Eigen::VectorXd::Zero(5);
  cmd.effector_q = Eigen::VectorXd::Zero(2);
  std::string e = test::error_of([&] { env.step(cmd); });
  EXPECT_NE(e.find("arm_q"), std::string::npos) << e;
  EXPECT_NE(e.find("[5]"), std::string::npos) << e;
  EXPECT_NE(e.find("[6]"), std::string::npos) << e;
  cmd.arm_q = env.robot_state().arm_q;
  cmd.arm_q[2] = std::nan("");
  e = test::error_of([&] { env.step(cmd); });
  EXPECT_NE(e.find("not finite"), std::string::npos) << e;
  EXPECT_EQ(env.steps(), 0);  // refused before anything ran
}

// The observation is computed once per control step: asking again returns the same one, a step
// gives a new one.
TEST(TaskFramework, ObservationIsPerStep) {
  const TaskConfig t = TaskConfig::load(kTasks + "/pick_place_gripper.yaml");
  PickPlaceEnv env(t, make_effector(t, registry()), false);
  env.reset("can", 1, 0);
  const auto expert = make_expert({true, 1, 3});
  expert->reset(env, 1);
  for (int i = 0; i < 60; ++i) env.step(expert->act(env).action);  // down to the object
  const TaskObservation o1 = env.observe(), o2 = env.observe();
  EXPECT_TRUE(o1.state == o2.state);
  env.step(expert->act(env).action);
  const TaskObservation o3 = env.observe();
  EXPECT_FALSE(o3.state == o1.state);
  EXPECT_TRUE(o3.state == env.effector().encode_state(env.robot_state()));
}

}  // namespace
}  // namespace vtla::tasks
