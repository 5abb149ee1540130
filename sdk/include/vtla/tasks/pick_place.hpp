#pragma once
// pick_place_gripper: the UR5 + parallel gripper on a table, one rigid object, a plate; and the
// pick-and-place expert it shares with pick_place_soft (docs/tasks.md, "pick_place_gripper").
// No MuJoCo in this header.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "vtla/tasks/arm_task_env.hpp"

namespace vtla::tasks {

class VTLA_API PickPlaceEnv : public ArmTaskEnv {
 public:
  PickPlaceEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render);
  ~PickPlaceEnv() override;

  void reset(const std::string& object, uint64_t seed, int cell) override;
  // Every active contact as "body_a/body_b" (diagnostics: what is touching what).
  std::vector<std::string> contact_pairs() const;

 protected:
  // On the plate, the pads off it and the gripper opened past the object.
  bool succeeded() const override;

 private:
  Eigen::VectorXd home_q_;
};

class SoftPickPlaceEnv;

// The scripted pick-and-place expert (docs/tasks.md, "Scripted expert"), one for rigid and soft
// objects: a phase machine on privileged state that sees its object through a view (a rigid
// body's pose, or a soft body's particles) and grips it in the style tuned for it. With touch it
// closes until both pads feel a target normal force (scaled by a seeded guess of the needed grip;
// on a soft object slowly after the first touch, since its force builds over millimetres of
// squeeze), checks after lifting that both pads still press and the object rose with the
// gripper, and on a failed grasp re-opens and retries (at most max_retries) with a 1.6x firmer
// grip. Without touch it closes to the width vision gives minus kBlindSqueeze and never retries.
class VTLA_API PickPlaceExpert {
 public:
  static constexpr double kBlindSqueeze = 0.006;  // m, the touch-off squeeze below the seen width

  PickPlaceExpert(const PickPlaceEnv& env, ExpertOptions options);
  PickPlaceExpert(const SoftPickPlaceEnv& env, ExpertOptions options);
  ~PickPlaceExpert();
  PickPlaceExpert(PickPlaceExpert&&) noexcept;
  // The next 10-D action (effector encode_action of the expert's target from the measured state)
  // on the environment the expert was made for.
  Eigen::VectorXd act(const ArmTaskEnv& env);
  int retries() const;
  std::string phase() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtla::tasks
