#pragma once
// Robot-side value types (Eigen, no LibTorch): what an end-effector reads and what it commands.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vtla/core/export.hpp"

namespace vtla {

// Measured robot state, as a controller would report it.
struct VTLA_CORE_API RobotState {
  Eigen::VectorXd arm_q;       // arm joint positions [rad], chain order (root to tip)
  Eigen::VectorXd effector_q;  // gripper/hand joint positions, in the effector's joint order
};

// One decoded action step: where the tool should be and what the fingers should do, already
// clamped to the URDF limits and the configured workspace.
struct VTLA_CORE_API EffectorCommand {
  Eigen::Isometry3d tool_pose = Eigen::Isometry3d::Identity();  // absolute, in the arm's root frame
  Eigen::VectorXd arm_q;        // joint targets from IK (empty when IK was not requested)
  bool ik_converged = false;    // meaningful only when arm_q is filled
  double gripper_width = 0.0;   // parallel gripper opening [m]; 0 for hands
  Eigen::VectorXd effector_q;   // finger joint targets, effector joint order
  bool clamped = false;         // true when any limit or workspace clamp changed the command
};

// Describes the action vector of an end-effector.
struct VTLA_CORE_API ActionSpace {
  int dim = 0;
  std::vector<std::string> names;  // one per dimension, e.g. "dx", "r6d_0", "gripper"
  std::vector<double> low;         // per-dimension bounds used for clamping/normalisation hints
  std::vector<double> high;
};

}  // namespace vtla
