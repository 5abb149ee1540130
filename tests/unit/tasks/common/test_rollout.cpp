// Rollout infrastructure (docs/tasks.md, "Commands"): the worker pool (results in plan order, equal
// to a sequential run; a throwing episode recorded, not aborted; setup errors and early stops),
// episode media (MP4 frame count and size, plot PNG size; skipped without EGL), the learned-policy
// controller (replanning count, clear errors for a policy that does not fit the task) and
// `vtla rollout` end to end with atomic outputs.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <mutex>

#include <opencv2/videoio.hpp>

#include "build_registry.hpp"
#include "skip_without_egl.hpp"
#include "error_of.hpp"
#include "tactile_probe.hpp"
#include "vtla/tasks/task.hpp"
#include "vtla/tasks/media.hpp"
#include "vtla/tasks/policy_controller.hpp"
#include "vtla/tasks/pool.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::tasks {
namespace {

namespace fs = std::filesystem;

const std::string kTask = std::string(VTLA_SOURCE_DIR) + "/configs/tasks/pick_place_gripper.yaml";
const std::string kVtla = std::string(VTLA_BINARY_DIR) + "/bin/vtla";
const std::string kVariant = std::string(VTLA_SOURCE_DIR) + "/configs/variants/omnivtla.yaml";
const std::string kHandVariant = std::string(VTLA_SOURCE_DIR) + "/configs/variants/omnivtla_hand.yaml";

using test::registry;

// A short task: episodes end (as timeouts) after `steps` control steps.
TaskConfig short_task(int steps) {
  TaskConfig t = TaskConfig::load(kTask);
  t.max_steps = steps;
  return t;
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("vtla_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// Names of leftover temp files (".tmp" anywhere in the name) under dir.
std::vector<std::string> temp_files(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos) out.push_back(e.path().string());
  return out;
}

// A PNG's width and height from its IHDR chunk.
std::pair<int, int> png_size(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  unsigned char h[24] = {0};
  in.read(reinterpret_cast<char*>(h), 24);
  if (!in || h[1] != 'P' || h[2] != 'N' || h[3] != 'G') return {0, 0};
  auto be = [&](int o) { return (h[o] << 24) | (h[o + 1] << 16) | (h[o + 2] << 8) | h[o + 3]; };
  return {be(16), be(20)};
}

bool same(const eval::EpisodeMetrics& a, const eval::EpisodeMetrics& b) {
  return a.episode == b.episode && a.object == b.object && a.success == b.success && a.completion_steps == b.completion_steps &&
         a.eef_smoothness == b.eef_smoothness && a.gripper_smoothness == b.gripper_smoothness &&
         a.max_gripper_width == b.max_gripper_width && a.failure == b.failure && a.retries == b.retries;
}

TEST(Rollout, PoolEqualsSequentialInPlanOrder) {
  const TaskConfig t = short_task(90);
  const auto eef = make_effector(t, registry());
  const auto plan = plan_episodes(t, {"can", "gum_tin", "milk_carton"}, 5, 3);
  std::vector<eval::EpisodeMetrics> seq;
  {
    auto env = make_env(t, eef, false);
    auto expert = make_expert({true, 0, 3});
    for (const auto& p : plan) {
      eval::EpisodeMetrics m = run_episode(*env, *expert, p.object, p.seed, p.cell);
      m.episode = p.index;
      seq.push_back(m);
    }
  }
  PoolSpec spec;
  spec.workers = 2;
  spec.make_env = [&](int) { return make_env(t, eef, false); };
  spec.make_controller = [](int) { return make_expert({true, 0, 3}); };
  std::vector<int> workers_seen;
  std::vector<eval::EpisodeMetrics> pooled;
  run_pool(plan, spec, [&](EpisodeResult& r) {
    pooled.push_back(r.metrics);
    workers_seen.push_back(r.worker);
    return true;
  });
  ASSERT_EQ(pooled.size(), seq.size());
  for (size_t i = 0; i < seq.size(); ++i) {
    EXPECT_EQ(pooled[i].episode, static_cast<int>(i));
    EXPECT_TRUE(same(pooled[i], seq[i])) << "episode " << i << ": " << pooled[i].completion_steps << " vs " << seq[i].completion_steps
                                         << ", " << pooled[i].eef_smoothness << " vs " << seq[i].eef_smoothness;
    EXPECT_GT(pooled[i].max_gripper_width, 0.07);  // the episodes ran (open gripper measured)
  }
  // One worker gives the same results too.
  spec.workers = 1;
  const std::vector<eval::EpisodeMetrics> one = run_pool(plan, spec);
  for (size_t i = 0; i < seq.size(); ++i) EXPECT_TRUE(same(one[i], seq[i])) << i;
}

// Throws at a given step of the episodes whose seed is `bad_seed`; otherwise holds still.
class FlakyController : public Controller {
 public:
  explicit FlakyController(uint64_t bad_seed) : bad_(bad_seed) {}
  void reset(TaskEnv&, uint64_t seed) override { seed_ = seed, n_ = 0; }
  ControlStep act(TaskEnv& env) override {
    if (seed_ == bad_ && ++n_ == 5) throw Error("flaky controller", "boom at step 5");
    Eigen::VectorXd a = Eigen::VectorXd::Zero(env.effector().action_space().dim);
    a[3] = a[7] = 1.0;  // identity rotation (6D: first two columns of I)
    a[9] = 0.085;
    return {a, std::nullopt};
  }

 private:
  uint64_t bad_, seed_ = 0;
  int n_ = 0;
};

TEST(Rollout, ThrowingEpisodeIsRecordedNotAborted) {
  const TaskConfig t = short_task(12);
  const auto eef = make_effector(t, registry());
  const auto plan = plan_episodes(t, {"can"}, 4, 9);
  PoolSpec spec;
  spec.workers = 2;
  std::map<int, int> envs_made;  // per worker
  std::mutex mu;
  spec.make_env = [&](int worker) {
    std::lock_guard<std::mutex> g(mu);
    ++envs_made[worker];
    return make_env(t, eef, false);
  };
  spec.make_controller = [&](int) { return std::make_unique<FlakyController>(plan[1].seed); };
  std::vector<EpisodeResult> got;
  run_pool(plan, spec, [&](EpisodeResult& r) {
    got.push_back(r);
    return true;
  });
  ASSERT_EQ(got.size(), 4u);
  EXPECT_EQ(got[1].metrics.failure.rfind("error: ", 0), 0u) << got[1].metrics.failure;
  EXPECT_NE(got[1].metrics.failure.find("boom at step 5"), std::string::npos) << got[1].metrics.failure;
  EXPECT_FALSE(got[1].metrics.success);
  EXPECT_EQ(got[1].metrics.object, "can");
  EXPECT_EQ(got[0].metrics.failure, "timeout after 12 steps");
  EXPECT_EQ(got[3].metrics.failure, "timeout after 12 steps");
  EXPECT_EQ(got[3].metrics.episode, 3);
  // The worker whose episode threw started afresh: it made a second environment (whichever worker
  // that was, and however many episodes the other one took on a loaded machine).
  int most = 0;
  for (const auto& [worker, n] : envs_made) most = std::max(most, n);
  EXPECT_EQ(most, 2);
}

TEST(Rollout, SetupErrorsEndTheRunAndEarlyStop) {
  const TaskConfig t = short_task(6);
  const auto eef = make_effector(t, registry());
  const auto plan = plan_episodes(t, {"can"}, 6, 1);
  PoolSpec spec;
  spec.workers = 2;
  spec.make_env = [&](int w) -> std::unique_ptr<TaskEnv> {
    if (w == 1) throw Error("worker setup", "no environment for worker 1");
    return make_env(t, eef, false);
  };
  spec.make_controller = [](int) { return make_expert({true, 0, 3}); };
  const std::string e = test::error_of([&] { run_pool(plan, spec); });
  EXPECT_NE(e.find("no environment for worker 1"), std::string::npos) << e;

  spec.make_env = [&](int) { return make_env(t, eef, false); };
  int seen = 0;
  const size_t delivered = run_pool(plan, spec, [&](EpisodeResult&) { return ++seen < 2; });
  EXPECT_EQ(delivered, 2u);
  EXPECT_EQ(seen, 2);
}

TEST(Rollout, PlotAndStripWithoutRendering) {
  const TaskConfig t = short_task(40);
  const fs::path dir = temp_dir("rollout_plot");
  auto env = make_env(t, make_effector(t, registry()), false);
  auto expert = make_expert({true, 0, 3});
  MediaOptions o;
  o.plot = (dir / "plot.png").string();
  o.tactile_strip = (dir / "strip.png").string();
  o.strip_frames = 5;
  o.title = "test";
  auto media = make_episode_media(t, o);
  const eval::EpisodeMetrics m =
      run_episode(*env, *expert, "can", 2, 0, nullptr, [&](TaskEnv& e, const Eigen::VectorXd& a) { media->step(e, a); });
  media->finish(*env, m);
  EXPECT_EQ(png_size(o.plot), (std::pair<int, int>{900, 640}));
  EXPECT_EQ(png_size(o.tactile_strip), (std::pair<int, int>{5 * 100 - 4, 96 + 18}));
  EXPECT_TRUE(temp_files(dir).empty());
  // A video needs camera images: a clear error on an environment without rendering.
  MediaOptions v;
  v.video = (dir / "v.mp4").string();
  auto vmedia = make_episode_media(t, v);
  env->reset("can", 2, 0);
  const std::string e = test::error_of([&] { vmedia->step(*env, Eigen::VectorXd::Zero(10)); });
  EXPECT_NE(e.find("without rendering"), std::string::npos) << e;
  fs::remove_all(dir);
}

TEST(Rollout, VideoHasOneFramePerStep) {
  const TaskConfig t = short_task(15);
  SKIP_WITHOUT_EGL();
  const fs::path dir = temp_dir("rollout_video");
  PoolSpec spec;
  spec.workers = 2;
  const auto eef = make_effector(t, registry());
  spec.make_env = [&](int) { return make_env(t, eef, true); };
  spec.make_controller = [](int) { return make_expert({true, 0, 3}); };
  spec.make_recorder = [&](const EpisodePlan& p) -> std::unique_ptr<EpisodeRecorder> {
    MediaOptions o;
    o.video = (dir / ("ep" + std::to_string(p.index) + ".mp4")).string();
    o.video_height = 128;
    return make_episode_media(t, o);
  };
  const auto rows = run_pool(plan_episodes(t, {"can", "gum_tin"}, 2, 4), spec);
  ASSERT_EQ(rows.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    cv::VideoCapture cap((dir / ("ep" + std::to_string(i) + ".mp4")).string());
    ASSERT_TRUE(cap.isOpened()) << i;
    EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)), 15);
    EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), 2 * 64 * 2);   // base | wrist, 64 px scaled x2
    EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT)), 64 * 2 + 22);  // + the caption bar
  }
  EXPECT_TRUE(temp_files(dir).empty());
  fs::remove_all(dir);
}

std::shared_ptr<Policy> tiny_policy(const std::string& variant) {
  PolicyOptions o;
  o.random_init = true;
  return std::make_shared<Policy>(Policy::from_config(variant, registry(), o));
}

TEST(Rollout, PolicyControllerReplansEveryKSteps) {
  const TaskConfig t = short_task(23);
  SKIP_WITHOUT_EGL();
  auto env = make_env(t, make_effector(t, registry()), true);
  PolicyController c(tiny_policy(kVariant), {4, 2, 0});
  EXPECT_EQ(c.execute_horizon(), 4);
  const eval::EpisodeMetrics m = run_episode(*env, c, "can", 5, 0);
  // Random weights may drive the arm out of reach (a recorded IK failure) before the limit.
  ASSERT_GT(env->steps(), 8) << m.failure;
  EXPECT_EQ(c.replans(), (env->steps() + 3) / 4) << env->steps() << " steps";
  if (env->failure().empty()) EXPECT_EQ(c.replans(), 6);  // ceil(23 / 4)
  EXPECT_TRUE(std::isfinite(m.eef_smoothness));
  // k = 0 executes whole chunks (the tiny head's horizon is 10).
  PolicyController whole(tiny_policy(kVariant), {0, 2, 0});
  EXPECT_EQ(whole.execute_horizon(), 10);
  run_episode(*env, whole, "can", 5, 0);
  EXPECT_EQ(whole.replans(), (env->steps() + 9) / 10) << env->steps() << " steps";
  const std::string e = test::error_of([&] { PolicyController bad(tiny_policy(kVariant), {11, 0, 0}); });
  EXPECT_NE(e.find("0..10"), std::string::npos) << e;
}

TEST(Rollout, PolicyWithObservationHistoryObservesTheStepsBeforeEachReplan) {
  // Diffusion Policy's two observation steps (the DP presets), with the regression head.
  const TaskConfig t = short_task(23);
  SKIP_WITHOUT_EGL();
  auto env = make_env(t, make_effector(t, registry()), true);
  PolicyOptions o;
  o.random_init = true;
  o.overrides = {"policy.action_head={type: action_head.regression, horizon: 16, action_dim: 10, cond_dim: 148}"};
  auto policy = std::make_shared<Policy>(Policy::from_config(std::string(VTLA_SOURCE_DIR) + "/configs/variants/dp.yaml", registry(), o));
  ASSERT_EQ(policy->history(), 2);
  PolicyController c(policy, {4, 0, 0});
  const eval::EpisodeMetrics m = run_episode(*env, c, "can", 5, 0);
  ASSERT_GT(env->steps(), 8) << m.failure;
  const int replans = (env->steps() + 3) / 4;
  EXPECT_EQ(c.replans(), replans);
  // One observation per replan, and one more at the last step of every chunk executed to its end
  // (the step before the next replan).
  EXPECT_EQ(c.observations(), replans + env->steps() / 4) << env->steps() << " steps";
  // With k = 1 every step replans and every step's observation is the next one's history.
  PolicyController every(policy, {1, 0, 0});
  run_episode(*env, every, "can", 5, 0);
  EXPECT_EQ(every.replans(), env->steps());
  EXPECT_EQ(every.observations(), env->steps());
}

TEST(Rollout, PolicyThatDoesNotFitTheTaskIsAClearError) {
  const TaskConfig t = short_task(5);
  auto env = make_env(t, make_effector(t, registry()), false);
  env->reset("can", 1, 0);
  // A hand policy (25-D) on the gripper task.
  const std::string hand = test::error_of([&] { check_policy_fits(*tiny_policy(kHandVariant), *env); });
  EXPECT_NE(hand.find("25-D"), std::string::npos) << hand;
  EXPECT_NE(hand.find("10-D"), std::string::npos) << hand;
  // A camera policy on an environment that renders nothing names the camera key.
  const auto gripper = tiny_policy(kVariant);
  const std::string cams = test::error_of([&] { check_policy_fits(*gripper, *env); });
  EXPECT_NE(cams.find("images/base"), std::string::npos) << cams;
  EXPECT_NE(cams.find("without rendering"), std::string::npos) << cams;
  // A task whose tactile group differs names the policy's key and the task's group.
  TaskObservation o = env->observe();
  o.width = o.height = 64;
  o.base_rgb.assign(64 * 64 * 3, 0);
  o.wrist_rgb = o.base_rgb;
  TaskConfig other = t;
  other.tactile_group = "hand";
  const std::string tac = test::error_of([&] { policy_observation(*gripper, o, other); });
  EXPECT_NE(tac.find("tactile/gripper"), std::string::npos) << tac;
  EXPECT_NE(tac.find("'hand'"), std::string::npos) << tac;
  // The wrong image size names both shapes.
  o.width = o.height = 32;
  o.base_rgb.assign(32 * 32 * 3, 0);
  o.wrist_rgb = o.base_rgb;
  const std::string size = test::error_of([&] { policy_observation(*gripper, o, t); });
  EXPECT_NE(size.find("[64,64,3]"), std::string::npos) << size;
  EXPECT_NE(size.find("[32,32,3]"), std::string::npos) << size;
}

TEST(Rollout, RolloutCommandWritesAtomicOutputs) {
  const fs::path dir = temp_dir("rollout_cli");
  const std::string cmd = kVtla + " rollout --task " + kTask +
                          " --policy expert --episodes 3 --workers 2 --max-steps 60 --seed 2 --plot --tactile-strip "
                          "--media-episodes 2 --quiet --out " + (dir / "run").string() + " > " + (dir / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream csv(dir / "run" / "metrics.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("episode,object,success,completion_steps,eef_smoothness,gripper_smoothness,max_gripper_width", 0), 0u);
  int rows = 0;
  for (std::string line; std::getline(csv, line);) rows += !line.empty();
  EXPECT_EQ(rows, 3);
  EXPECT_TRUE(fs::exists(dir / "run" / "summary.md"));
  EXPECT_EQ(png_size(dir / "run" / "plots" / "episode_0000_can.png").first, 900);
  EXPECT_TRUE(fs::exists(dir / "run" / "plots" / "episode_0001_coffee_bottle.png"));
  EXPECT_FALSE(fs::exists(dir / "run" / "plots" / "episode_0002_gum_tin.png"));  // --media-episodes 2
  EXPECT_TRUE(fs::exists(dir / "run" / "tactile" / "episode_0000_can.png"));
  EXPECT_TRUE(temp_files(dir).empty());
  fs::remove_all(dir);
}

TEST(Rollout, LearnedPolicyRolloutEndToEnd) {
  const TaskConfig t = short_task(5);
  SKIP_WITHOUT_EGL();
  const fs::path dir = temp_dir("rollout_policy");
  const std::string base = kVtla + " rollout --task " + kTask + " --episodes 2 --max-steps 12 --execute-horizon 5 --flow-steps 2 "
                           "--random-init --threads 1 --quiet --out " + (dir / "run").string();
  const std::string cmd = base + " --policy " + kVariant + " --video " + (dir / "first.mp4").string() + " > " +
                          (dir / "log.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  std::ifstream csv(dir / "run" / "metrics.csv");
  std::string header, row, row2;
  std::getline(csv, header);
  std::getline(csv, row);
  std::getline(csv, row2);
  EXPECT_EQ(row.rfind("0,can,0,", 0), 0u) << row;  // random weights fail the task: that is fine
  EXPECT_EQ(row2.rfind("1,coffee_bottle,0,", 0), 0u) << row2;
  const int steps = std::stoi(row.substr(std::string("0,can,0,").size()));  // completion_steps = steps run
  EXPECT_GT(steps, 0);
  EXPECT_LE(steps, 12);
  std::ifstream log(dir / "log.txt");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("executing 5 of 10 actions per chunk, LibTorch threads 1"), std::string::npos) << text;
  cv::VideoCapture cap((dir / "first.mp4").string());
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_COUNT)), steps);
  EXPECT_TRUE(temp_files(dir).empty());
  // A hand policy on the gripper task: one clear error before any episode runs.
  const std::string bad = base + " --policy " + kHandVariant + " > " + (dir / "bad.txt").string() + " 2>&1";
  EXPECT_NE(std::system(bad.c_str()), 0);
  std::ifstream b(dir / "bad.txt");
  const std::string btext((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
  EXPECT_NE(btext.find("25-D"), std::string::npos) << btext;
  fs::remove_all(dir);
}

// ---- Tactile input forms and the policy's decoded commands (PolicyController) ----

PluginRegistry& probe_registry() {
  static PluginRegistry* r = [] {
    auto* reg = new PluginRegistry();
    reg->scan_directory(VTLA_PLUGIN_DIR);
    reg->scan_directory(test::probe_plugin_dir());
    return reg;
  }();
  return *r;
}

// A camera-free tiny policy (so no EGL is needed): the prompt, a raw-force probe encoder and an
// image probe encoder on tactile/gripper (tests/unit/policy/tactile_probe_plugin.cpp), flow
// matching, the parallel gripper with the task's decoding.
std::shared_ptr<Policy> tactile_forms_policy() {
  const fs::path file = temp_dir("tactile_forms_policy") / "policy.yaml";
  const std::string src = VTLA_SOURCE_DIR;
  std::ofstream(file) << "base: [" << src << "/configs/scales/tiny.yaml, " << src << "/configs/variants/families/pi0_gripper.yaml]\n"
                      << "name: tactile_forms\n"
                         "policy:\n"
                         "  encoders:\n"
                         "    - {preset: prompt}\n"
                         "    - {type: encoder.test_tactile_probe, probe: rollout_forces, form: forces, taxels: 108}\n"
                         "    - {type: encoder.test_tactile_probe, probe: rollout_image, form: image, image_size: 32}\n";
  PolicyOptions o;
  o.random_init = true;
  auto p = std::make_shared<Policy>(Policy::from_config(file.string(), probe_registry(), o));
  fs::remove_all(file.parent_path());
  return p;
}

// The task's forces, flattened in pad order as the policy's [1,n,3] float32.
torch::Tensor task_forces(const TaskObservation& o) {
  std::vector<float> v;
  for (const auto& pad : o.tactile.pads)
    for (const auto& f : pad) v.insert(v.end(), {static_cast<float>(f.fx), static_cast<float>(f.fy), static_cast<float>(f.fz)});
  return torch::tensor(v).reshape({1, -1, 3});
}

TEST(Rollout, ForceAndImageTactileEncodersDriveAnEpisode) {
  const TaskConfig t = short_task(24);
  auto env = make_env(t, make_effector(t, probe_registry()), false);
  const auto policy = tactile_forms_policy();
  PolicyController c(policy, {4, 2, 0});
  env->reset("can", 7, 0);
  c.reset(*env, 7);

  // policy_observation feeds the task's raw forces; the force encoder gets them as they are.
  TaskObservation pressed = env->observe();
  double k = 0.0;
  for (auto& pad : pressed.tactile.pads)
    for (auto& f : pad) {
      f = tactile::Force3{0.01 * k, -0.02 * k, 0.05 * k};
      k += 1.0;
    }
  policy->act(policy_observation(*policy, pressed, t), {env->robot_state()});
  EXPECT_TRUE(torch::equal(test::probe_seen(probe_registry(), "rollout_forces"), task_forces(pressed)));
  EXPECT_EQ(test::probe_seen(probe_registry(), "rollout_image").sizes(), (torch::IntArrayRef{1, 3, 32, 32}));

  int replans = 0, steps = 0;
  while (!env->done()) {
    const TaskObservation o = env->observe();
    const RobotState before = env->robot_state();
    const ControlStep s = c.act(*env);
    if (c.replans() != replans) {  // a chunk was predicted from this step's observation
      replans = c.replans();
      EXPECT_TRUE(torch::equal(test::probe_seen(probe_registry(), "rollout_forces"), task_forces(o))) << "step " << steps;
      EXPECT_EQ(test::probe_seen(probe_registry(), "rollout_image").sizes(), (torch::IntArrayRef{1, 3, 32, 32}));
    }
    // The policy's decoded command (IK solved once, by the policy) goes to the environment as is.
    ASSERT_TRUE(s.command.has_value()) << "step " << steps;
    ASSERT_EQ(s.command->arm_q.size(), 6);
    EXPECT_TRUE(s.command->arm_q.allFinite());
    EXPECT_TRUE(env->effector().arm_chain().within_limits(s.command->arm_q, 1e-9)) << "step " << steps;
    // The recorded action is that command's pose seen from the measured state.
    ASSERT_EQ(s.action.size(), 10);
    const EffectorCommand back = env->effector().decode_poses(s.action.transpose(), before).at(0);
    EXPECT_LT((back.tool_pose.translation() - s.command->tool_pose.translation()).norm(), 1e-9) << "step " << steps;
    EXPECT_NEAR(back.gripper_width, s.command->gripper_width, 1e-12);
    env->step(*s.command);
    ++steps;
  }
  EXPECT_EQ(replans, (steps + 3) / 4) << steps << " steps";
  if (env->failure().empty()) EXPECT_EQ(steps, 24);

  // The same policy through the episode runner.
  PolicyController whole(policy, {0, 2, 0});
  const eval::EpisodeMetrics m = run_episode(*env, whole, "gum_tin", 8, 1);
  EXPECT_GT(env->steps(), 0) << m.failure;
  EXPECT_EQ(whole.replans(), (env->steps() + 9) / 10);
  EXPECT_TRUE(std::isfinite(m.eef_smoothness));
}

TEST(Rollout, PolicyWhoseEffectorDecodesDifferentlyIsRefused) {
  const TaskConfig t = short_task(5);
  auto env = make_env(t, make_effector(t, registry()), false);
  env->reset("can", 1, 0);
  auto with = [&](const std::string& set) {
    PolicyOptions o;
    o.random_init = true;
    o.overrides = {set};
    return test::error_of([&] { check_policy_fits(Policy::from_config(kVariant, registry(), o), *env); });
  };
  const std::string rel = with("policy.end_effector.relative_to=previous");
  EXPECT_NE(rel.find(kTask), std::string::npos) << rel;
  EXPECT_NE(rel.find("end_effector.relative_to: the policy's is previous (--set"), std::string::npos) << rel;
  EXPECT_NE(rel.find("'s is chunk_start (" + kTask), std::string::npos) << rel;
  const std::string ws = with("policy.end_effector.workspace_max=[0.8, 0.5, 0.7]");
  EXPECT_NE(ws.find("end_effector.workspace_max"), std::string::npos) << ws;
  EXPECT_NE(ws.find("[0.8, 0.5, 0.7]"), std::string::npos) << ws;
  EXPECT_NE(ws.find("[0.8, 0.5, 0.6]"), std::string::npos) << ws;
  const std::string tip = with("policy.end_effector.tip_link=gripper_base_link");
  EXPECT_NE(tip.find("end_effector.tip_link"), std::string::npos) << tip;
  // The same effector decoding (the variant's own block) passes this check; what fails then is
  // the cameras this environment does not render.
  const std::string cams = test::error_of([&] { check_policy_fits(*tiny_policy(kVariant), *env); });
  EXPECT_NE(cams.find("images/base"), std::string::npos) << cams;
}

}  // namespace
}  // namespace vtla::tasks
