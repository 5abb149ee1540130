#pragma once
// command_violations(ee, cmd, limits): every way one decoded EffectorCommand breaks the guarantees an
// arm end-effector gives for any action (plugins/effectors/*/README.md), one line each; empty when
// it breaks none. Shared by the effector property test and the rollout test with extreme policies.
//   - no NaN/Inf anywhere in the command;
//   - target_pose a proper rotation, its position inside the configured workspace box;
//   - tool_pose a proper rotation inside the box (within the IK position tolerance when it is FK of
//     joints that did not converge);
//   - arm_q (when IK ran) inside the URDF joint limits, and tool_pose agreeing with FK(arm_q):
//     equal to the target when IK converged (FK within the IK tolerances), equal to FK otherwise;
//     ik_position_error / ik_rotation_error as reported;
//   - effector_q inside each effector joint's URDF limits, gripper_width inside [0, max width].
// No LibTorch here.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vtla/core/end_effector.hpp"

namespace vtla::test {

struct CommandLimits {
  Eigen::Vector3d workspace_min, workspace_max;
  double position_tolerance = 1e-5;  // the effectors' default ik_position_tolerance [m]
  double rotation_tolerance = 1e-4;  // the effectors' default ik_rotation_tolerance [rad]

  // The box from the effector's decoding_config (what it was configured with), default tolerances.
  static CommandLimits of(const EndEffector& ee) {
    const ConfigNode d = ee.decoding_config();
    const std::vector<double> lo = d.at("workspace_min").as_float_list(), hi = d.at("workspace_max").as_float_list();
    CommandLimits l;
    l.workspace_min = Eigen::Vector3d(lo.at(0), lo.at(1), lo.at(2));
    l.workspace_max = Eigen::Vector3d(hi.at(0), hi.at(1), hi.at(2));
    return l;
  }
};

namespace detail {

inline std::string fmt(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v;
  return os.str();
}

inline void check_pose(const Eigen::Isometry3d& T, const char* what, const CommandLimits& l, double tolerance,
                       std::vector<std::string>& out) {
  if (!T.matrix().allFinite()) {
    out.push_back(std::string(what) + " is not finite");
    return;
  }
  const Eigen::Matrix3d R = T.linear();
  const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (ortho > 1e-9 || R.determinant() < 0.0) out.push_back(std::string(what) + " is not a proper rotation (|R^T R - I| = " + fmt(ortho) + ")");
  static const char* axes[] = {"x", "y", "z"};
  const Eigen::Vector3d p = T.translation();
  for (int i = 0; i < 3; ++i)
    if (p[i] < l.workspace_min[i] - tolerance || p[i] > l.workspace_max[i] + tolerance)
      out.push_back(std::string(what) + " " + axes[i] + " = " + fmt(p[i]) + " outside the workspace [" + fmt(l.workspace_min[i]) +
                    ", " + fmt(l.workspace_max[i]) + "]");
}

inline double angle_between(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

}  // namespace detail

// `ik`: the command came from decode() of an effector with solve_ik on (arm_q must be filled).
inline std::vector<std::string> command_violations(const EndEffector& ee, const EffectorCommand& cmd, const CommandLimits& l,
                                                   bool ik) {
  using detail::fmt;
  std::vector<std::string> out;
  detail::check_pose(cmd.target_pose, "target_pose", l, 0.0, out);
  const KinematicChain& chain = ee.arm_chain();
  const bool has_q = cmd.arm_q.size() > 0;
  if (ik && !has_q) out.push_back("arm_q is empty although IK was requested");
  if (!has_q) {
    if (cmd.tool_pose.matrix() != cmd.target_pose.matrix()) out.push_back("without joint targets tool_pose differs from target_pose");
  }
  detail::check_pose(cmd.tool_pose, "tool_pose", l, has_q && !cmd.ik_converged ? l.position_tolerance : 0.0, out);
  if (has_q) {
    if (cmd.arm_q.size() != chain.dof()) {
      out.push_back("arm_q has " + std::to_string(cmd.arm_q.size()) + " entries; the chain has " + std::to_string(chain.dof()));
    } else if (!cmd.arm_q.allFinite()) {
      out.push_back("arm_q is not finite");
    } else {
      for (int i = 0; i < chain.dof(); ++i) {
        const JointInfo& j = chain.joints()[static_cast<size_t>(i)];
        if (j.has_limits && (cmd.arm_q[i] < j.lower || cmd.arm_q[i] > j.upper))
          out.push_back("arm_q[" + std::to_string(i) + "] (" + j.name + ") = " + fmt(cmd.arm_q[i]) + " outside the URDF limits [" +
                        fmt(j.lower) + ", " + fmt(j.upper) + "]");
      }
      const Eigen::Isometry3d fk = chain.forward(cmd.arm_q);
      const double dp = (fk.translation() - cmd.tool_pose.translation()).norm();
      const double dr = detail::angle_between(fk.linear(), cmd.tool_pose.linear());
      if (cmd.ik_converged) {
        if (cmd.tool_pose.matrix() != cmd.target_pose.matrix()) out.push_back("IK converged but tool_pose is not the target");
        if (dp > l.position_tolerance + 1e-12 || dr > l.rotation_tolerance + 1e-9)
          out.push_back("IK converged but FK(arm_q) is " + fmt(dp) + " m / " + fmt(dr) + " rad from tool_pose");
      } else if (dp > 1e-9 || dr > 1e-9) {
        out.push_back("IK failed and tool_pose is " + fmt(dp) + " m / " + fmt(dr) + " rad from FK(arm_q)");
      }
      const double ep = (fk.translation() - cmd.target_pose.translation()).norm();
      const double er = detail::angle_between(fk.linear(), cmd.target_pose.linear());
      if (!(std::abs(ep - cmd.ik_position_error) <= 1e-9) || !(std::abs(er - cmd.ik_rotation_error) <= 1e-7))
        out.push_back("ik_position_error / ik_rotation_error " + fmt(cmd.ik_position_error) + " / " + fmt(cmd.ik_rotation_error) +
                      " but FK(arm_q) is " + fmt(ep) + " m / " + fmt(er) + " rad from the target");
    }
  }
  const std::vector<std::string> names = ee.effector_joint_names();
  if (cmd.effector_q.size() != static_cast<Eigen::Index>(names.size())) {
    out.push_back("effector_q has " + std::to_string(cmd.effector_q.size()) + " entries; the effector has " +
                  std::to_string(names.size()) + " joints");
  } else {
    for (size_t i = 0; i < names.size(); ++i) {
      const double q = cmd.effector_q[static_cast<Eigen::Index>(i)];
      const JointInfo& j = ee.model().joint(names[i]);
      if (!std::isfinite(q)) out.push_back("effector_q[" + std::to_string(i) + "] (" + j.name + ") is not finite");
      else if (j.has_limits && (q < j.lower || q > j.upper))
        out.push_back("effector_q[" + std::to_string(i) + "] (" + j.name + ") = " + fmt(q) + " outside the URDF limits [" +
                      fmt(j.lower) + ", " + fmt(j.upper) + "]");
    }
  }
  const ActionSpace& as = ee.action_space();
  if (!std::isfinite(cmd.gripper_width)) out.push_back("gripper_width is not finite");
  else if (as.names.back() == "gripper" && (cmd.gripper_width < as.low.back() || cmd.gripper_width > as.high.back()))
    out.push_back("gripper_width = " + fmt(cmd.gripper_width) + " outside [" + fmt(as.low.back()) + ", " + fmt(as.high.back()) + "]");
  else if (as.names.back() != "gripper" && cmd.gripper_width != 0.0)
    out.push_back("gripper_width = " + fmt(cmd.gripper_width) + " on an effector without a gripper");
  return out;
}

}  // namespace vtla::test
