#pragma once
// What the arm-mounted end-effectors (parallel gripper, dexterous hand) share: a URDF, an arm chain
// root -> TCP, the 9-D relative pose part of the action (vtla/core/pose_action.hpp), a workspace,
// optional IK, and the state/action bookkeeping. A derived class only says what the tail of the
// action vector means (a gripper width, or hand joint positions) and how it is clamped.
//
// Compiled into each effector plugin (not exported; every plugin has hidden visibility).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vtla/core/config.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/core/kinematics.hpp"
#include "vtla/core/plugin.hpp"
#include "vtla/core/pose_action.hpp"

// Parameters every arm effector declares, spliced into a plugin's kParams array. The two plugins
// differ only in their default URDF and TCP link.
#define VTLA_ARM_EFFECTOR_PARAMS(DEFAULT_URDF, DEFAULT_TIP)                                                              \
  vtla::Param("urdf", "path").def(DEFAULT_URDF).doc("robot description (arm + effector); relative paths are looked up "  \
                                                    "beside the config file, then in the config search dirs"),             \
  vtla::Param("root_link", "string").def("base_link").doc("arm chain root: the frame of poses, dp and the workspace"),    \
  vtla::Param("tip_link", "string").def(DEFAULT_TIP).doc("the tool centre point (TCP) frame the pose actions move"),      \
  vtla::Param("state", "choice").def("eef").choices("eef|joint")                                                           \
      .doc("proprioception: eef = [x, y, z, r6d, effector]; joint = arm joints + effector joints"),                      \
  vtla::Param("relative_to", "choice").def("chunk_start").choices("chunk_start|previous")                                  \
      .doc("chunk_start: every step relative to the pose when the chunk was predicted; previous: to the step before"),   \
  vtla::Param("workspace_min", "float_list").def("[0.15, -0.4, 0.0]")                                                      \
      .doc("lower corner [x, y, z] (m, root frame) the TCP is clamped to; the default box, in front of the base (+x), "   \
           "is reachable tool-down everywhere by the UR5 with either effector; z = 0 is the mounting plane"),             \
  vtla::Param("workspace_max", "float_list").def("[0.65, 0.4, 0.35]")                                                     \
      .doc("upper corner [x, y, z] (m, root frame); set both corners for another robot or mounting"),                   \
  vtla::Param("solve_ik", "bool").def("true")                                                                              \
      .doc("also fill arm_q by damped-least-squares IK (seeded with the current arm_q, then the previous step); "         \
           "false when a Cartesian controller takes tool_pose"),                                                          \
  vtla::Param("ik_position_tolerance", "float").def("1.0e-5").min(1e-12).doc("IK convergence: position error [m]"),     \
  vtla::Param("ik_rotation_tolerance", "float").def("1.0e-4").min(1e-12).doc("IK convergence: rotation error [rad]"),   \
  vtla::Param("ik_max_iterations", "int").def("300").min(1).max(100000).doc("IK iterations per attempt"),               \
  vtla::Param("ik_damping", "float").def("0.001").min(0.0).doc("DLS damping floor lambda (error-adaptive damping, see IkOptions)"),                                     \
  vtla::Param("ik_restarts", "int").def("0").min(0).max(1000)                                                              \
      .doc("random restarts when the seeded solve fails; 0 keeps commands on the seed's IK branch (continuity)")

namespace vtla::effectors {

class ArmEffector : public EndEffector {
 public:
  const ActionSpace& action_space() const override { return action_space_; }
  int state_dim() const override { return static_cast<int>(state_names().size()); }
  std::vector<std::string> state_names() const override;
  Eigen::VectorXd encode_state(const RobotState& state) const override;
  std::vector<EffectorCommand> decode(const Eigen::MatrixXd& actions, const RobotState& current) const override;
  std::vector<EffectorCommand> decode_poses(const Eigen::MatrixXd& actions, const RobotState& current) const override;
  Eigen::VectorXd encode_action(const EffectorCommand& target, const RobotState& reference) const override;

  const RobotModel& model() const override { return model_; }
  const KinematicChain& arm_chain() const override { return chain_; }
  std::vector<std::string> effector_joint_names() const override;
  Eigen::Isometry3d tool_pose(const RobotState& state) const override;
  std::string summary() const override;
  // root_link, tip_link, state, relative_to, workspace_min, workspace_max.
  ConfigNode decoding_config() const override;

 protected:
  // Reads the common parameters, loads the URDF and builds the arm chain; errors name the config
  // key's file:line.
  explicit ArmEffector(const PluginArgs& args);

  // Called once by the derived constructor: the effector joints (effector_q order, from config key
  // `key`), and the action tail (names with bounds). Builds the action space.
  void set_effector(const std::string& key, std::vector<JointInfo> joints, std::vector<std::string> tail_names, std::vector<double> tail_low,
                    std::vector<double> tail_high);

  // Turns the action tail of one step into effector_q / gripper_width, clamped; sets cmd.clamped when
  // any value moved.
  virtual void decode_tail(const Eigen::VectorXd& tail, EffectorCommand& cmd) const = 0;
  // The action tail that decode_tail would turn into `target`.
  virtual Eigen::VectorXd encode_tail(const EffectorCommand& target) const = 0;
  // The effector part of an `eef` state from measured effector_q, and its names.
  virtual Eigen::VectorXd eef_state_tail(const Eigen::VectorXd& effector_q) const = 0;
  virtual std::vector<std::string> eef_state_tail_names() const = 0;
  // The effector's part of summary(), e.g. "fingers a+b, max width 0.085 m".
  virtual std::string effector_summary() const = 0;

  // decode() and decode_poses(): the chunk's poses from `current`, IK when `ik`.
  std::vector<EffectorCommand> decode_chunk(const Eigen::MatrixXd& actions, const RobotState& current, bool ik) const;
  // IK for one decoded step (see EffectorCommand): fills arm_q, ik_converged, the IK errors and,
  // when IK fails, tool_pose = FK(arm_q). `seed` moves on to the solution when it converged.
  void solve_step(EffectorCommand& cmd, Eigen::VectorXd& seed) const;
  bool in_workspace(const Eigen::Vector3d& p, double tolerance) const;
  // An Error naming the step when any value of the command is not finite.
  void check_command(const EffectorCommand& cmd, size_t step) const;
  // Checks sizes and finiteness of a state; `need_effector`: effector_q must be present.
  void check_state(const RobotState& state, bool need_effector, const std::string& what) const;
  // Location of a config key, for error context ("file.yaml:4:3: tip_link").
  std::string where(const std::string& key) const;
  // Looks up a joint of the URDF for `key`; errors name the key and the joints that exist.
  const JointInfo& joint_for(const std::string& name, const std::string& key) const;

  std::string type_;
  ConfigNode config_;  // the checked block (defaults filled)
  std::string urdf_path_;
  RobotModel model_;
  KinematicChain chain_;
  bool joint_state_ = false;
  RelativeTo relative_to_ = RelativeTo::ChunkStart;
  Workspace workspace_;
  bool solve_ik_ = false;
  IkOptions ik_;
  std::vector<JointInfo> effector_joints_;
  ActionSpace action_space_;
  int tail_dim_ = 0;
};

}  // namespace vtla::effectors
