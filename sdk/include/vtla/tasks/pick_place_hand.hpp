#pragma once
// pick_place_hand: the UR5 + the 16-joint four-finger hand (11 tactile pads) stands a bottle from a
// seeded grid on the table onto a plate; and its scripted expert (docs/tasks.md, "pick_place_hand").
// No MuJoCo in this header.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "vtla/tasks/arm_task_env.hpp"

namespace vtla::tasks {

class VTLA_API PickPlaceHandEnv : public ArmTaskEnv {
 public:
  // Fingers in the order finger_forces() reports them.
  static constexpr int kFingers = 4;  // index, middle, ring, thumb

  PickPlaceHandEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render);
  ~PickPlaceHandEnv() override;

  void reset(const std::string& object, uint64_t seed, int cell) override;
  // The thumb-tip to index-tip distance [m] (the hand's opening; docs/tasks.md, "Metrics").
  double gripper_width() const override;

  // The hand's open pose (fingers straight, thumb swung in front of the palm): 16 joint angles.
  Eigen::VectorXd open_hand() const;

  // Privileged state for the scripted expert.
  // Total pad compression [N] per finger (tip + proximal pad): index, middle, ring, thumb.
  std::array<double, kFingers> finger_forces() const;
  double palm_force() const;             // the three palm pads [N]
  bool object_touches_hand() const;      // any hand or arm geom (pads included) touches the object

  struct Impl;

 protected:
  // Upright on the plate and let go by the whole hand.
  bool succeeded() const override;

 private:
  std::unique_ptr<Impl> impl_;
};

// The scripted side-grasp expert on privileged state (docs/tasks.md, "pick_place_hand"): the palm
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

}  // namespace vtla::tasks
