#pragma once
// The benchmark's simulated task as a robot (vtla/serve/robot_interface.hpp), so that
// vtla::ControlLoop drives it as it would drive a real robot: observe() renders the cameras and reads
// the taxels into the policy's observation (policy_observation), send() executes one decoded
// command with TaskEnv::step(EffectorCommand), one control step of the task (its substeps of
// physics). Paced by the loop, the simulation then runs in wall-clock real time. Built with
// VTLA_WITH_SIM.
//
//   tasks::TaskRobot robot(*env, *policy);
//   ControlLoopOptions o;
//   o.rate_hz = env->task().control_hz;
//   o.history = static_cast<int>(policy->history());
//   ControlLoop loop(policy_predictor(policy), o);
//   ControlStats s = loop.run(robot);   // until env->done()
#include <memory>

#include "vtla/export.hpp"
#include "vtla/serve/robot_interface.hpp"
#include "vtla/tasks/task.hpp"

namespace vtla {
class Policy;
}

namespace vtla::tasks {

class VTLA_API TaskRobot : public RobotInterface {
 public:
  // Both must outlive the robot. The policy only names the observation keys to feed.
  TaskRobot(TaskEnv& env, const Policy& policy);
  Observation observe() override;           // policy_observation(policy, env.observe(), task)
  RobotState state() override;              // env.robot_state()
  // env.step(command); a command without IK joint targets (the policy's effector configured with
  // solve_ik: false) is re-encoded against the measured state and decoded by the environment.
  void send(const EffectorCommand& command) override;
  bool done() override;                     // env.done()
  TaskEnv& env() { return env_; }

 private:
  TaskEnv& env_;
  const Policy& policy_;
};

}  // namespace vtla::tasks
