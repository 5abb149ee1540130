#pragma once
// What vtla::ControlLoop drives (vtla/serve/control_loop.hpp): a robot seen through its sensors and
// commanded with decoded end-effector commands. A real robot driver implements it; so does the
// benchmark's simulated task (vtla/tasks/task_robot.hpp, which steps the simulation once per send).
// No LibTorch in this header: Observation is only declared (vtla/core/types.hpp defines it).
#include "vtla/core/robot_types.hpp"
#include "vtla/export.hpp"

namespace vtla {

struct Observation;

class VTLA_API RobotInterface {
 public:
  virtual ~RobotInterface();
  // The policy's observation of the robot now, batch 1, one observation step: cameras, tactile
  // forces, the encoded state, the prompt (the keys Policy::observation_keys() names).
  virtual Observation observe() = 0;
  // The measured joints now; a chunk predicted from the observation taken with it is decoded (IK
  // included) from this state.
  virtual RobotState state() = 0;
  // Executes one decoded command (IK joint targets, effector targets). Called once per control tick
  // on the control thread; it should return well within the tick (a real driver enqueues it).
  virtual void send(const EffectorCommand& command) = 0;
  // True once the task is over (a simulated episode's success, failure or step limit): run() stops.
  virtual bool done() { return false; }
};

}  // namespace vtla
