#pragma once
// EndEffector: the action space of a robot's tool and its meaning. It encodes proprioception,
// decodes (unnormalised) action chunks into clamped robot commands, and owns the arm's kinematic
// chain (FK/IK) from the URDF. No LibTorch in this interface: it is also used in control loops.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vtla/core/config.hpp"
#include "vtla/core/export.hpp"
#include "vtla/core/kinematics.hpp"
#include "vtla/core/robot_types.hpp"

namespace vtla {

class VTLA_CORE_API EndEffector {
 public:
  static constexpr const char* kKind = "end_effector";
  virtual ~EndEffector();

  virtual const ActionSpace& action_space() const = 0;
  virtual int state_dim() const = 0;
  virtual std::vector<std::string> state_names() const = 0;
  // Proprioception vector for the policy (EEF pose + fingers, or joints; see the plugin's `state`).
  virtual Eigen::VectorXd encode_state(const RobotState& state) const = 0;
  // actions: H x dim, unnormalised. Rejects NaN/Inf with an Error naming step and dimension.
  // Relative parts integrate from `current` (the state when the chunk was predicted).
  virtual std::vector<EffectorCommand> decode(const Eigen::MatrixXd& actions, const RobotState& current) const = 0;
  // decode() without IK: tool poses, effector joints and clamp flags only (arm_q empty,
  // ik_converged false), for callers that want actions, not joint targets. The default runs
  // decode() and drops arm_q; effectors that solve IK override it to skip the solve.
  virtual std::vector<EffectorCommand> decode_poses(const Eigen::MatrixXd& actions, const RobotState& current) const;
  // One action that decode() would turn into `target` from `reference` (used to record demos).
  virtual Eigen::VectorXd encode_action(const EffectorCommand& target, const RobotState& reference) const = 0;

  virtual const RobotModel& model() const = 0;
  virtual const KinematicChain& arm_chain() const = 0;
  virtual std::vector<std::string> effector_joint_names() const = 0;
  // Tool pose of a state by FK over the arm chain.
  virtual Eigen::Isometry3d tool_pose(const RobotState& state) const = 0;
  virtual std::string summary() const = 0;  // one line for `vtla inspect`
  // The parameters besides the type that decide what an action and a state mean (frames,
  // relative_to, workspace ...): a map of the checked config values, locations kept, so that two
  // effectors (a policy's and an environment's) can be compared key by key before one's actions
  // drive the other. The default, an empty map, leaves only the type, dims and joints to compare.
  virtual ConfigNode decoding_config() const;
};

}  // namespace vtla
