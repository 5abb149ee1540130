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
//
// target_pose is what the action asked for (decoded, then clamped into the workspace). tool_pose is
// where the command puts the tool: without IK the target itself; with IK (arm_q filled) the target
// when IK converged (then FK(arm_q) is within the IK tolerances of it), otherwise FK(arm_q) exactly,
// so tool_pose and arm_q never disagree. ik_position_error / ik_rotation_error say how far FK(arm_q)
// is from target_pose.
struct VTLA_CORE_API EffectorCommand {
  Eigen::Isometry3d tool_pose = Eigen::Isometry3d::Identity();    // absolute, in the arm's root frame
  Eigen::Isometry3d target_pose = Eigen::Isometry3d::Identity();  // the clamped pose the action asked for
  Eigen::VectorXd arm_q;        // joint targets from IK (empty when IK was not requested)
  bool ik_converged = false;    // meaningful only when arm_q is filled
  double ik_position_error = 0.0;  // |FK(arm_q) - target_pose| [m], when arm_q is filled
  double ik_rotation_error = 0.0;  // angle between FK(arm_q) and target_pose [rad], when arm_q is filled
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
