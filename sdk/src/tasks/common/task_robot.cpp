// A task environment as a RobotInterface (vtla/tasks/task_robot.hpp).
#include "vtla/tasks/task_robot.hpp"

#include "vtla/core/end_effector.hpp"
#include "vtla/core/types.hpp"
#include "vtla/tasks/policy_controller.hpp"

namespace vtla::tasks {

TaskRobot::TaskRobot(TaskEnv& env, const Policy& policy) : env_(env), policy_(policy) {}

Observation TaskRobot::observe() { return policy_observation(policy_, env_.observe(), env_.task()); }

RobotState TaskRobot::state() { return env_.robot_state(); }

void TaskRobot::send(const EffectorCommand& command) {
  if (command.arm_q.size() == env_.effector().arm_chain().dof()) env_.step(command);
  else env_.step(env_.effector().encode_action(command, env_.robot_state()));
}

bool TaskRobot::done() { return env_.done(); }

}  // namespace vtla::tasks
