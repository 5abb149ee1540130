#pragma once
// What every arm task shares (docs/tasks.md, "Task framework"): the UR5 + effector rig, the
// episode's bookkeeping (steps, latched success, failure), observations rendered once per control
// step, the episode's object with its seeded mass and friction, the plate, and the rigid object's
// pose and on-plate check. A task kind derives from it and writes only what is its own: its scene,
// its success test and its privileged queries. No MuJoCo in this header.
#include <array>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "vtla/tasks/task.hpp"

namespace vtla::tasks {

namespace detail {
class ArmRig;
}

class VTLA_API ArmTaskEnv : public TaskEnv {
 public:
  ~ArmTaskEnv() override;
  ArmTaskEnv(const ArmTaskEnv&) = delete;
  ArmTaskEnv& operator=(const ArmTaskEnv&) = delete;

  // Observations are computed once per control step; render() and observe() blank the cameras
  // the kind says are occluded (camera_blanked).
  TaskObservation observe() override;
  // Executes the action (or command), then latches success when the kind's succeeded() holds.
  void step(const Eigen::VectorXd& action) override;
  void step(const EffectorCommand& command) override;
  bool done() const override;
  bool success() const override;
  int steps() const override;
  int success_step() const override;
  const std::string& failure() const override;
  // "pick up the <label> and move it to the plate" (kinds with another goal override it).
  std::string prompt() const override;
  const std::string& object_name() const override;
  RobotState robot_state() const override;
  Eigen::Isometry3d tcp_pose() const override;
  // The parallel gripper's opening: the sum of its finger travels [m] (a hand overrides it).
  double gripper_width() const override;
  std::vector<uint8_t> render(const std::string& camera) override;
  const TaskConfig& task() const override;
  const EndEffector& effector() const override;

  // Privileged state for the scripted experts and the tests.
  const ObjectSpec& object() const;  // the episode's object (Error before the first reset)
  double object_mass() const;        // this episode's draw [kg]
  double object_friction() const;    // this episode's sliding friction
  // The object body's pose (a soft object: its composite's centre body, not its surface).
  Eigen::Isometry3d object_pose() const;
  // Resting on the plate: upright (a box or cylinder), bottom on the plate's top, within the
  // plate's radius less 1 cm, slower than 3 cm/s. Soft objects override it.
  virtual bool object_on_plate() const;
  std::array<double, 2> plate_xy() const;
  double plate_top() const;
  // Total compression [N] of the layout's pad `pad` and of its first two pads (the parallel
  // gripper's left and right).
  double pad_force(int pad) const;
  std::array<double, 2> pad_normal_forces() const;
  // Does any pad touch a geom of the object (is_object_geom)?
  bool object_touches_pads() const;

 protected:
  ArmTaskEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render);

  // The start of every arm task's reset: the object by name and the seeded draws in the order all
  // kinds share (mass, friction, then the yaw on the table), at the grid cell's position. `rng`
  // goes on for the kind's own draws.
  struct EpisodeStart {
    std::mt19937_64 rng;
    std::array<double, 2> xy{0, 0};
    double yaw = 0.0;
  };
  EpisodeStart begin_episode(const std::string& object, uint64_t seed, int cell);
  // After the scene is loaded: the object's body (its name in the scene).
  void find_object_body(const std::string& body_name);
  int object_body() const { return object_body_; }

  // The kind's success test after each executed step (success latches at the first true).
  virtual bool succeeded() const = 0;
  // Is this camera's image blanked at the current state (an occlusion rule)? Default: never.
  virtual bool camera_blanked(const std::string& camera) const;
  // Is geom g part of the object (object_touches_pads)? Default: a geom of the object's body.
  virtual bool is_object_geom(int geom) const;

  detail::ArmRig& arm() { return *arm_; }
  const detail::ArmRig& arm() const { return *arm_; }

 private:
  void after_step();

  std::unique_ptr<detail::ArmRig> arm_;
  const ObjectSpec* object_ = nullptr;
  double mass_ = 0.0, friction_ = 0.0;
  int object_body_ = -1;
};

}  // namespace vtla::tasks
