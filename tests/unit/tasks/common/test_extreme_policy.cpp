// Limits hold through a rollout, whatever the policy predicts. A camera-free tiny policy (prompt +
// tactile ViT, flow matching, the task's parallel gripper decoding) gets its action head's output
// layer scaled by 1e6, so that every chunk is extreme (dp of kilometres, 6D columns of 1e6, gripper
// widths of 1e6 m); a second copy gets one NaN weight. Through PolicyController and through
// LoopController every command handed to the simulator must pass command_violations()
// (tests/support/command_limits.hpp) and every recorded action must be finite; the NaN policy's
// chunk is refused with an error naming the step and the dimension, before any command reaches the
// simulator. `vtla rollout` on both saved as checkpoints: a completed run, and for the NaN policy an
// episode failure that says why. No cameras, so no EGL is needed.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>

#include <torch/torch.h>

#include "build_registry.hpp"
#include "command_limits.hpp"
#include "error_of.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/tasks/loop_controller.hpp"
#include "vtla/tasks/policy_controller.hpp"
#include "vtla/tasks/task.hpp"

namespace vtla::tasks {
namespace {

namespace fs = std::filesystem;

const std::string kSrc = VTLA_SOURCE_DIR;
const std::string kTask = kSrc + "/configs/tasks/pick_place_gripper.yaml";
const std::string kVtla = std::string(VTLA_BINARY_DIR) + "/bin/vtla";

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("vtla_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// A tiny policy that reads no camera; `scale` multiplies the action head's output layer, `nan` puts
// a NaN into its first weight.
std::shared_ptr<Policy> extreme_policy(double scale, bool nan) {
  const fs::path file = temp_dir("extreme_policy") / "policy.yaml";
  std::ofstream(file) << "base: [" << kSrc << "/configs/scales/tiny.yaml, " << kSrc << "/configs/variants/families/pi0_gripper.yaml]\n"
                      << "name: extreme_actions\n"
                         "policy:\n"
                         "  encoders:\n"
                         "    - {preset: prompt}\n"
                         "    - {preset: tactile_tac}\n";
  PolicyOptions o;
  o.random_init = true;
  auto p = std::make_shared<Policy>(Policy::from_config(file.string(), test::registry(), o));
  fs::remove_all(file.parent_path());
  torch::NoGradGuard no_grad;
  int touched = 0;
  for (auto& [name, t] : p->named_parameters(false))
    if (name.rfind("action_head.action_out_proj.", 0) == 0) {
      t.mul_(scale);
      if (nan && name.find("weight") != std::string::npos) t.view(-1)[0].fill_(std::numeric_limits<float>::quiet_NaN());
      ++touched;
    }
  EXPECT_EQ(touched, 2) << "the flow-matching head's output layer (weight, bias)";
  return p;
}

TaskConfig short_task(int steps) {
  TaskConfig t = TaskConfig::load(kTask);
  t.max_steps = steps;
  return t;
}

// Checks what a controller hands the environment, then passes it on.
class CheckedController : public Controller {
 public:
  explicit CheckedController(Controller& inner) : inner_(inner) {}
  void reset(TaskEnv& env, uint64_t seed) override { inner_.reset(env, seed); }
  ControlStep act(TaskEnv& env) override {
    const ControlStep s = inner_.act(env);
    const std::string at = "step " + std::to_string(steps) + ": ";
    ++steps;
    if (!s.action.allFinite()) violations.push_back(at + "the recorded action is not finite");
    if (!s.command) {
      violations.push_back(at + "no command (the policy solves IK, so every step carries one)");
      return s;
    }
    ++commands;
    clamped += s.command->clamped;
    ik_failed += !s.command->ik_converged;
    const test::CommandLimits limits = test::CommandLimits::of(env.effector());
    for (const std::string& v : test::command_violations(env.effector(), *s.command, limits, true)) violations.push_back(at + v);
    return s;
  }
  int steps = 0, commands = 0, clamped = 0, ik_failed = 0;
  std::vector<std::string> violations;

 private:
  Controller& inner_;
};

void expect_clean(const CheckedController& c, const TaskEnv& env) {
  EXPECT_GT(c.commands, 0);
  EXPECT_EQ(c.commands, c.steps);
  EXPECT_GT(c.clamped, 0) << "a 1e6-scaled head should hit the workspace and width clamps";
  for (size_t i = 0; i < std::min<size_t>(c.violations.size(), 10); ++i) ADD_FAILURE() << c.violations[i];
  EXPECT_TRUE(c.violations.empty()) << c.violations.size() << " violations in " << c.commands << " commands";
  const RobotState rs = env.robot_state();
  EXPECT_TRUE(rs.arm_q.allFinite() && rs.effector_q.allFinite());
}

TEST(ExtremePolicy, ScaledActionHeadKeepsEveryCommandInsideTheLimits) {
  const TaskConfig t = short_task(30);
  auto env = make_env(t, make_effector(t, test::registry()), false);
  const auto policy = extreme_policy(1e6, false);
  {
    // The raw chunk really is extreme.
    env->reset("can", 3, 0);
    const ActionChunk chunk = policy->act(policy_observation(*policy, env->observe(), t), {env->robot_state()});
    EXPECT_GT(chunk.actions.abs().max().item<float>(), 1e3f);
  }
  PolicyController inner(policy, {5, 2, 0});
  CheckedController c(inner);
  const eval::EpisodeMetrics m = run_episode(*env, c, "can", 3, 0);
  std::printf("PolicyController, action head x1e6: %d commands checked, %d clamped, %d IK failed, %zu violations (%s)\n", c.commands,
              c.clamped, c.ik_failed, c.violations.size(), m.failure.c_str());
  EXPECT_EQ(c.steps, 30) << m.failure;
  expect_clean(c, *env);
}

TEST(ExtremePolicy, ScaledActionHeadThroughTheControlLoop) {
  const TaskConfig t = short_task(20);
  auto env = make_env(t, make_effector(t, test::registry()), false);
  LoopControllerOptions o;
  o.loop.execute_horizon = 5;
  o.flow_steps = 2;
  LoopController inner(extreme_policy(1e6, false), o);
  CheckedController c(inner);
  const eval::EpisodeMetrics m = run_episode(*env, c, "gum_tin", 4, 1);
  std::printf("LoopController, action head x1e6: %d commands checked, %d clamped, %d IK failed, %zu violations (%s)\n", c.commands,
              c.clamped, c.ik_failed, c.violations.size(), m.failure.c_str());
  EXPECT_EQ(c.steps, 20) << m.failure;
  expect_clean(c, *env);
}

TEST(ExtremePolicy, NanWeightIsRefusedBeforeAnyCommandReachesTheSimulator) {
  const TaskConfig t = short_task(10);
  auto env = make_env(t, make_effector(t, test::registry()), false);
  PolicyController inner(extreme_policy(1.0, true), {5, 2, 0});
  CheckedController c(inner);
  const std::string msg = test::error_of([&] { run_episode(*env, c, "can", 3, 0); });
  EXPECT_NE(msg.find("end_effector.parallel_gripper: decode"), std::string::npos) << msg;
  EXPECT_NE(msg.find("action step 0, dimension '"), std::string::npos) << msg;
  EXPECT_NE(msg.find("is NaN"), std::string::npos) << msg;
  EXPECT_EQ(c.steps, 0);
  EXPECT_EQ(env->steps(), 0);  // nothing was executed
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(ExtremePolicy, RolloutCommandWithExtremeAndNanCheckpoints) {
  const fs::path dir = temp_dir("extreme_rollout");
  extreme_policy(1e6, false)->save((dir / "scaled").string());
  extreme_policy(1.0, true)->save((dir / "nan").string());
  auto run = [&](const std::string& name) {
    const std::string cmd = kVtla + " rollout --task " + kTask + " --policy " + (dir / name).string() +
                            " --episodes 2 --max-steps 15 --execute-horizon 5 --flow-steps 2 --threads 1 --quiet --out " +
                            (dir / ("run_" + name)).string() + " > " + (dir / (name + ".log")).string() + " 2>&1";
    EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd << "\n" << read(dir / (name + ".log"));
    return read(dir / ("run_" + name) / "metrics.csv");
  };
  // Extreme but finite actions: both episodes run to the step limit (clamped, held where IK fails).
  const std::string scaled = run("scaled");
  EXPECT_NE(scaled.find("\n0,can,0,15,"), std::string::npos) << scaled;
  EXPECT_NE(scaled.find("\n1,coffee_bottle,0,15,"), std::string::npos) << scaled;
  EXPECT_EQ(scaled.find("error"), std::string::npos) << scaled;
  EXPECT_EQ(scaled.find("diverged"), std::string::npos) << scaled;
  // A NaN action: each episode is a recorded failure that names the step and the dimension.
  const std::string nan = run("nan");
  std::printf("vtla rollout, one NaN weight, metrics.csv:\n%s", nan.c_str());
  EXPECT_NE(nan.find("\n0,can,0,0,"), std::string::npos) << nan;
  EXPECT_NE(nan.find("action step 0, dimension '"), std::string::npos) << nan;
  EXPECT_NE(nan.find("is NaN"), std::string::npos) << nan;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vtla::tasks
