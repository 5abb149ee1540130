#pragma once
// The tactile manipulation benchmark (docs/tasks.md): task configs
// (configs/tasks/*.yaml), the simulated environment, the scripted expert and the episode runner
// behind `vtla datagen demos` and `vtla rollout`. Built with VTLA_WITH_SIM. No MuJoCo or
// LibTorch in this header.
//
//   tasks::TaskConfig task = tasks::TaskConfig::load(tasks::find_task("pick_place_gripper"));
//   auto env = tasks::make_env(task, tasks::make_effector(task, registry), /*render=*/true);
//   auto expert = tasks::make_expert({/*touch=*/true});
//   eval::EpisodeMetrics m = tasks::run_episode(*env, *expert, "can", seed, cell);
//
// The concrete environments and experts have their own headers (vtla/tasks/pick_place.hpp, ...);
// the arm tasks share vtla/tasks/arm_task_env.hpp.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vtla/eval/metrics.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/data/episodes.hpp"
#include "vtla/export.hpp"
#include "vtla/tactile/tactile.hpp"

namespace vtla {
class PluginRegistry;
}

namespace vtla::tasks {

// One manipulated object: a primitive with per-episode mass and friction drawn uniformly from
// the ranges (seeded), so vision cannot tell how hard to squeeze.
struct VTLA_API ObjectSpec {
  std::string name;                        // id, e.g. "can"
  std::string label;                       // prompt text, e.g. "can"
  std::string shape = "box";               // box | cylinder, or a kind's own shapes
  std::array<double, 3> size{0.05, 0.05, 0.1};  // full extents x, y, z [m] (cylinder: diameter, diameter, height)
  std::array<double, 2> mass{0.2, 0.3};    // kg
  std::array<double, 2> friction{0.5, 1.0};
  std::array<double, 4> rgba{0.7, 0.7, 0.7, 1.0};
  bool unseen = false;                     // held out of the demonstrations
  ConfigNode node;                         // the object's entry, for keys only one kind reads
};

// A task file (configs/tasks/<name>.yaml; every key documented in docs/tasks.md).
struct VTLA_API TaskConfig {
  std::string name, source;
  std::string kind = "pick_place";   // which environment: pick_place | pick_place_hand | peg_insertion
  std::string tactile_group = "gripper";  // the episode file's tactile group for the layout's pads
  ConfigNode root;                   // the whole file, for keys only one kind reads
  ConfigNode effector;               // the end_effector block (end_effector.parallel_gripper)
  std::string urdf;                  // resolved path
  std::string layout;                // resolved tactile layout path
  // How the simulated pads turn contacts into taxel forces: geometry (default) | contact_points
  // (the earlier model, kept to reproduce data made with it; docs/sim.md, "Taxel pressure").
  std::string tactile_model = "geometry";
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
  int demos_per_object = 40;         // `vtla datagen demos` default count per training object
  std::vector<ObjectSpec> objects;

  static TaskConfig load(const std::string& path);
  const ObjectSpec& object(const std::string& name) const;  // Error listing the names
  std::vector<std::string> object_names(bool unseen) const;
  int grid_cells() const { return grid_nx * grid_ny; }
  // The table position of grid cell `cell` (mod grid_cells): x varies fastest.
  std::array<double, 2> grid_xy(int cell) const;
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

// A benchmark environment (docs/tasks.md): the robot, its effector and the
// task's objects in MuJoCo, stepped at control rate with the effector's actions. Every task
// implements it (pick_place_gripper, pick_place_soft, pick_place_hand, peg_insertion); policies,
// experts, the episode runner and the rollout tools only see this interface.
class VTLA_API TaskEnv {
 public:
  virtual ~TaskEnv();
  // A new episode: the object at grid cell `cell` (mod grid_cells) with seeded variation; the arm
  // at its home pose, the effector open.
  virtual void reset(const std::string& object, uint64_t seed, int cell) = 0;
  virtual TaskObservation observe() = 0;
  // Executes one action (decoded by the effector from the current state, IK to joint targets)
  // over `substeps` physics steps. A wrong action width is an Error naming both shapes. A diverged
  // simulation (NaN, MuJoCo's bad-qacc reset) or a MuJoCo / decode error ends the episode with
  // failure() set; it never throws for that.
  virtual void step(const Eigen::VectorXd& action) = 0;
  // Executes a command that is decoded already (joint targets arm_q and effector_q, as
  // EndEffector::decode returns them: IK solved, limits enforced) as is, with no second decode or
  // IK. Joint targets of the wrong width or non-finite are an Error naming the shapes.
  virtual void step(const EffectorCommand& command) = 0;

  virtual bool done() const = 0;        // success, failure or max_steps reached
  virtual bool success() const = 0;     // reached (and latched) at some step
  virtual int steps() const = 0;        // control steps executed
  virtual int success_step() const = 0; // the step count when success was first seen (0 before)
  virtual const std::string& failure() const = 0;  // "" unless the episode diverged / errored
  virtual std::string prompt() const = 0;
  virtual const std::string& object_name() const = 0;

  virtual RobotState robot_state() const = 0;
  virtual Eigen::Isometry3d tcp_pose() const = 0;
  // The effector's opening [m]: the parallel gripper's finger travel sum; a hand's thumb-to-
  // fingertip span (docs/tasks.md, "Metrics").
  virtual double gripper_width() const = 0;
  // Renders one of the task's cameras ("base", "wrist") at the task's image size; Error when the
  // environment was built without rendering.
  virtual std::vector<uint8_t> render(const std::string& camera) = 0;

  virtual const TaskConfig& task() const = 0;
  virtual const EndEffector& effector() const = 0;
  double dt() const { return 1.0 / task().control_hz; }
};

// The environment for a task's `kind` (one of task_kinds()). Error naming the task file for an
// unknown kind (listing the kinds) or an effector whose action space the task cannot use.
VTLA_API std::unique_ptr<TaskEnv> make_env(const TaskConfig& task, std::shared_ptr<const EndEffector> effector,
                                           bool render);

// One control step as a controller asks for it: the action in the task effector's action space
// (what the episode records and the metrics read) and, when the controller has decoded it already
// (a learned policy's chunk, decoded and IK-solved once by Policy::act), the command that the
// environment executes as is. Without a command the environment decodes the action itself.
struct VTLA_API ControlStep {
  Eigen::VectorXd action;
  std::optional<EffectorCommand> command;
};

// Anything that drives an environment one step at a time: the scripted experts, a learned
// policy executing action chunks. reset() is called after every env.reset().
class VTLA_API Controller {
 public:
  virtual ~Controller();
  virtual void reset(TaskEnv& env, uint64_t seed) = 0;
  virtual ControlStep act(TaskEnv& env) = 0;
  virtual int retries() const { return 0; }  // grasp / insertion retries so far (experts)
};

struct VTLA_API ExpertOptions {
  bool touch = true;      // tactile/contact checks with retries
  uint64_t seed = 0;      // natural variation (speeds, offsets, pauses); reset() sets it per episode
  int max_retries = 3;
};

// The task kind's scripted expert (privileged state, the policies' action space) as a
// controller; reset() builds the episode's expert with the episode seed (the kind is the
// environment's, so one controller serves any task).
VTLA_API std::unique_ptr<Controller> make_expert(ExpertOptions options);

// One task kind: the value of a task file's `kind:`, what it is, its environment and its scripted
// expert. task_kinds() is the one list: make_env, make_expert, their errors and `vtla task list`
// read it.
struct VTLA_API TaskKind {
  std::string name;
  std::string summary;
  std::function<std::unique_ptr<TaskEnv>(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render)>
      make_env;
  // The kind's expert for one episode on `env`; Error when env is not of this kind.
  std::function<std::unique_ptr<Controller>(const TaskEnv& env, const ExpertOptions& options)> make_expert;
};
VTLA_API const std::vector<TaskKind>& task_kinds();
// The kind named `name`; Error at `where` listing every kind otherwise.
VTLA_API const TaskKind& task_kind(const std::string& name, const std::string& where);

// One episode from reset to done. With `record`, every step's observation (images only when the
// env renders) and action go into it (attrs filled: prompt, task, object, success, fps); with
// `on_step`, it is called after every executed step (video frames, plots).
VTLA_API eval::EpisodeMetrics run_episode(TaskEnv& env, Controller& controller, const std::string& object, uint64_t seed,
                                    int cell, Episode* record = nullptr,
                                    const std::function<void(TaskEnv&, const Eigen::VectorXd&)>& on_step = {});
// The same with the task's scripted expert.
VTLA_API eval::EpisodeMetrics run_expert_episode(TaskEnv& env, const std::string& object, uint64_t seed, int cell,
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

}  // namespace vtla::tasks
