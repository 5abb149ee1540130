#pragma once
// The tactile manipulation benchmark (docs/sim.md, "Benchmark tasks"): task configs
// (configs/tasks/*.yaml), the simulated environment, the scripted expert and the episode runner
// behind `vtla datagen demos` and `vtla rollout`. Built with VTLA_WITH_SIM. No MuJoCo or
// LibTorch in this header.
//
//   bench::TaskConfig task = bench::TaskConfig::load(bench::find_task("pick_place_gripper"));
//   auto eef = bench::make_effector(task, registry);
//   bench::PickPlaceEnv env(task, eef, /*render=*/true);
//   env.reset("can", seed, cell);
//   bench::ScriptedExpert expert(env, {true, seed});
//   while (!env.done()) env.step(expert.act(env));
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vtla/bench_metrics.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/episodes.hpp"
#include "vtla/export.hpp"
#include "vtla/tactile.hpp"

namespace vtla {
class PluginRegistry;
}

namespace vtla::bench {

// One manipulated object: a primitive with per-episode mass and friction drawn uniformly from
// the ranges (seeded), so vision cannot tell how hard to squeeze.
struct VTLA_API ObjectSpec {
  std::string name;                        // id, e.g. "can"
  std::string label;                       // prompt text, e.g. "can"
  std::string shape = "box";               // box | cylinder
  std::array<double, 3> size{0.05, 0.05, 0.1};  // full extents x, y, z [m] (cylinder: diameter, diameter, height)
  std::array<double, 2> mass{0.2, 0.3};    // kg
  std::array<double, 2> friction{0.5, 1.0};
  std::array<double, 4> rgba{0.7, 0.7, 0.7, 1.0};
  bool unseen = false;                     // held out of the demonstrations
};

// A task file (configs/tasks/<name>.yaml; every key documented in docs/sim.md).
struct VTLA_API TaskConfig {
  std::string name, source;
  ConfigNode effector;               // the end_effector block (end_effector.parallel_gripper)
  std::string urdf;                  // resolved path
  std::string layout;                // resolved tactile layout path
  double control_hz = 30.0;
  int substeps = 20;                 // physics steps per control step
  int max_steps = 1500;
  int image_width = 64, image_height = 64;
  std::array<double, 2> grid_x{0.40, 0.50}, grid_y{-0.20, -0.08};
  int grid_nx = 3, grid_ny = 3;
  double yaw_jitter = 0.3;           // rad, uniform +- around 0
  std::array<double, 2> plate_xy{0.45, 0.20};
  double plate_radius = 0.085;
  double arm_kp = 2500.0, wrist_kp = 600.0, finger_kp = 800.0;  // position actuator gains
  std::vector<ObjectSpec> objects;

  static TaskConfig load(const std::string& path);
  const ObjectSpec& object(const std::string& name) const;  // Error listing the names
  std::vector<std::string> object_names(bool unseen) const;
  int grid_cells() const { return grid_nx * grid_ny; }
};

// configs/tasks/<name>.yaml through the config search path (or `name` itself when it is a file).
VTLA_API std::string find_task(const std::string& name);
// The task's end-effector plugin, created from its `end_effector` block.
VTLA_API std::shared_ptr<const EndEffector> make_effector(const TaskConfig& task, PluginRegistry& registry);

// What the policy sees each control step.
struct VTLA_API TaskObservation {
  int width = 0, height = 0;
  std::vector<uint8_t> base_rgb, wrist_rgb;  // H x W x 3 (empty when rendering is off)
  tactile::TactileFrame tactile;             // raw forces [N], layout pad order
  Eigen::VectorXd state;                     // the effector's encode_state
  std::string prompt;
};

// pick_place_gripper: the UR5 + parallel gripper on a table, one object, a plate.
class VTLA_API PickPlaceEnv {
 public:
  PickPlaceEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render);
  ~PickPlaceEnv();
  PickPlaceEnv(const PickPlaceEnv&) = delete;
  PickPlaceEnv& operator=(const PickPlaceEnv&) = delete;

  // A new episode: the object at grid cell `cell` (mod grid_cells) with a seeded yaw, mass and
  // friction; the arm at its home pose, gripper open.
  void reset(const std::string& object, uint64_t seed, int cell);
  TaskObservation observe();
  // Executes one 10-D action (decoded by the effector from the current state, IK to joint
  // targets) over `substeps` physics steps. A diverged simulation (NaN, MuJoCo's bad-qacc reset)
  // or a MuJoCo error ends the episode with failure() set; it never throws for that.
  void step(const Eigen::VectorXd& action);

  bool done() const;        // success, failure or max_steps reached
  bool success() const;     // reached (and latched) at some step
  int steps() const;        // control steps executed
  int success_step() const; // the step count when success was first seen (0 before)
  const std::string& failure() const;  // "" unless the episode diverged / errored
  std::string prompt() const;

  // Measured robot state and poses (arm root frame = world here).
  RobotState robot_state() const;
  Eigen::Isometry3d tcp_pose() const;
  double gripper_width() const;  // sum of finger travels [m]
  // Privileged state for the scripted expert.
  const ObjectSpec& object() const;
  Eigen::Isometry3d object_pose() const;
  double object_mass() const;
  double object_friction() const;
  std::array<double, 2> plate_xy() const;
  double plate_top() const;
  std::array<double, 2> pad_normal_forces() const;  // total compression per pad [N]
  bool object_touches_pads() const;
  bool object_on_plate() const;  // the placement part of success (resting on the plate)
  // Every active contact as "body_a/body_b" (diagnostics: what is touching what).
  std::vector<std::string> contact_pairs() const;

  const TaskConfig& task() const;
  const EndEffector& effector() const;
  double dt() const { return 1.0 / task().control_hz; }

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

struct VTLA_API ExpertOptions {
  bool touch = true;      // tactile grip regulation and grasp checks with retries
  uint64_t seed = 0;      // natural variation (speeds, offsets, pauses)
  int max_retries = 3;
};

// A scripted pick-and-place expert on privileged state (object pose, plate). With touch it closes
// until both pads feel a target normal force (scaled by a seeded guess of the needed grip), checks
// after lifting that both pads still press and the object rose with the gripper, and on a failed
// grasp re-opens and retries (at most max_retries) with a 1.6x firmer grip. Without touch it
// closes to a width from vision (the object's width minus a fixed squeeze) and never retries.
class VTLA_API ScriptedExpert {
 public:
  ScriptedExpert(const PickPlaceEnv& env, ExpertOptions options);
  ~ScriptedExpert();
  // The next 10-D action (effector encode_action of the expert's target from the measured state).
  Eigen::VectorXd act(const PickPlaceEnv& env);
  int retries() const;
  std::string phase() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// One expert episode from reset to done. With `record`, every step's observation (images only
// when the env renders) and action go into it (attrs filled: prompt, task, object, success, fps).
VTLA_API EpisodeMetrics run_expert_episode(PickPlaceEnv& env, const std::string& object, uint64_t seed, int cell,
                                           const ExpertOptions& expert, Episode* record = nullptr);

// Episode i of a run: object objects[i % n], grid cell (i / n) % cells, seed derived from (seed, i).
struct VTLA_API EpisodePlan {
  int index = 0;
  std::string object;
  int cell = 0;
  uint64_t seed = 0;
};
VTLA_API std::vector<EpisodePlan> plan_episodes(const TaskConfig& task, const std::vector<std::string>& objects, int n,
                                                uint64_t seed);

}  // namespace vtla::bench
