#pragma once
// pick_place_gripper (and pick_place_soft): the UR5 + parallel gripper on a table, one object, a
// plate; and its scripted expert (docs/sim.md, "pick_place_gripper"). No MuJoCo in this header.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "vtla/bench.hpp"

namespace vtla::bench {

class VTLA_API PickPlaceEnv : public TaskEnv {
 public:
  PickPlaceEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render);
  ~PickPlaceEnv() override;
  PickPlaceEnv(const PickPlaceEnv&) = delete;
  PickPlaceEnv& operator=(const PickPlaceEnv&) = delete;

  void reset(const std::string& object, uint64_t seed, int cell) override;
  TaskObservation observe() override;
  void step(const Eigen::VectorXd& action) override;
  bool done() const override;
  bool success() const override;
  int steps() const override;
  int success_step() const override;
  const std::string& failure() const override;
  std::string prompt() const override;
  const std::string& object_name() const override;
  RobotState robot_state() const override;
  Eigen::Isometry3d tcp_pose() const override;
  double gripper_width() const override;  // sum of finger travels [m]
  std::vector<uint8_t> render(const std::string& camera) override;
  const TaskConfig& task() const override;
  const EndEffector& effector() const override;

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

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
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

}  // namespace vtla::bench
