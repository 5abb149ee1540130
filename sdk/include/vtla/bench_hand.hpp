#pragma once
// pick_place_hand: the UR5 + the 16-joint four-finger hand (11 tactile pads) stands a bottle from a
// seeded grid on the table onto a plate; and its scripted expert (docs/sim.md, "pick_place_hand").
// No MuJoCo in this header.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "vtla/bench.hpp"

namespace vtla::bench {

class VTLA_API PickPlaceHandEnv : public TaskEnv {
 public:
  // Fingers in the order finger_forces() reports them.
  static constexpr int kFingers = 4;  // index, middle, ring, thumb

  PickPlaceHandEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render);
  ~PickPlaceHandEnv() override;
  PickPlaceHandEnv(const PickPlaceHandEnv&) = delete;
  PickPlaceHandEnv& operator=(const PickPlaceHandEnv&) = delete;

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
  // The thumb-tip to index-tip distance [m] (the hand's opening; docs/sim.md, "Metrics").
  double gripper_width() const override;
  std::vector<uint8_t> render(const std::string& camera) override;
  const TaskConfig& task() const override;
  const EndEffector& effector() const override;

  // The hand's open pose (fingers straight, thumb swung in front of the palm): 16 joint angles.
  Eigen::VectorXd open_hand() const;

  // Privileged state for the scripted expert.
  const ObjectSpec& object() const;
  Eigen::Isometry3d object_pose() const;
  double object_mass() const;
  double object_friction() const;
  std::array<double, 2> plate_xy() const;
  double plate_top() const;
  // Total pad compression [N] per finger (tip + proximal pad): index, middle, ring, thumb.
  std::array<double, kFingers> finger_forces() const;
  double palm_force() const;             // the three palm pads [N]
  bool object_touches_hand() const;      // any hand or arm geom (pads included) touches the object
  bool object_on_plate() const;          // the placement part of success (upright, resting on the plate)

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// The scripted side-grasp expert on privileged state (docs/sim.md, "pick_place_hand"): the palm
// approaches the bottle's side, the three fingers hook around it, touch regulates each finger's
// grip and checks the lift; without touch the fingers close to angles planned from the seen width.
class VTLA_API HandExpert {
 public:
  HandExpert(const PickPlaceHandEnv& env, ExpertOptions options);
  ~HandExpert();
  // The next 25-D action (effector encode_action of the expert's target from the measured state).
  Eigen::VectorXd act(const PickPlaceHandEnv& env);
  int retries() const;
  std::string phase() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtla::bench
