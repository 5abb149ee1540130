#include "arm_effector.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "vtla/core/config_dirs.hpp"
#include "vtla/core/error.hpp"

namespace vtla::effectors {

namespace {

std::string join(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

std::string size_list(const Eigen::VectorXd& v) { return shape_string({v.size()}); }

}  // namespace

ArmEffector::ArmEffector(const PluginArgs& args) : type_(args.type), config_(args.config) {
  const ConfigNode& cfg = config_;
  urdf_path_ = resolve_config_path(cfg.at("urdf"), default_config_dirs());
  try {
    model_ = RobotModel::from_file(urdf_path_);
  } catch (const Error& e) {
    throw e.with_context(where("urdf"));
  }
  const std::string root = cfg.at("root_link").as_string();
  const std::string tip = cfg.at("tip_link").as_string();
  if (!model_.has_link(root))
    throw Error(where("root_link"), "link '" + root + "' is not in " + urdf_path_ + " (robot " + model_.name() + ")");
  if (!model_.has_link(tip))
    throw Error(where("tip_link"), "link '" + tip + "' is not in " + urdf_path_ + " (robot " + model_.name() + ")");
  try {
    chain_ = model_.chain(tip, root);
  } catch (const Error& e) {
    throw e.with_context(where("tip_link"));
  }
  if (chain_.dof() == 0)
    throw Error(where("tip_link"), "chain " + root + " -> " + tip + " in " + urdf_path_ + " has no movable joints");

  joint_state_ = cfg.at("state").as_string() == "joint";
  relative_to_ = parse_relative_to(cfg.at("relative_to").as_string(), where("relative_to"));
  workspace_ = Workspace::from_bounds(cfg.at("workspace_min").as_float_list(), cfg.at("workspace_max").as_float_list(),
                                      where("workspace_min") + " / workspace_max");
  solve_ik_ = cfg.at("solve_ik").as_bool();
  ik_.position_tolerance = cfg.at("ik_position_tolerance").as_float();
  ik_.rotation_tolerance = cfg.at("ik_rotation_tolerance").as_float();
  ik_.max_iterations = static_cast<int>(cfg.at("ik_max_iterations").as_int());
  ik_.damping = cfg.at("ik_damping").as_float();
  ik_.restarts = static_cast<int>(cfg.at("ik_restarts").as_int());
  ik_.respect_limits = true;  // commands never leave the URDF joint limits
}

std::string ArmEffector::where(const std::string& key) const {
  const ConfigNode* v = config_.find(key);
  const std::string loc = v ? v->loc().str() : config_.loc().str();
  return (loc.empty() ? type_ : loc) + ": " + key;
}

const JointInfo& ArmEffector::joint_for(const std::string& name, const std::string& key) const {
  try {
    return model_.joint(name);
  } catch (const Error& e) {
    throw e.with_context(where(key));
  }
}

void ArmEffector::set_effector(const std::string& key, std::vector<JointInfo> joints, std::vector<std::string> tail_names,
                               std::vector<double> tail_low, std::vector<double> tail_high) {
  const auto arm_names = chain_.joint_names();
  for (const auto& j : joints)
    if (std::find(arm_names.begin(), arm_names.end(), j.name) != arm_names.end())
      throw Error(where(key), "effector joint '" + j.name + "' is on the arm chain " + chain_.root() + " -> " + chain_.tip() +
                             "; pick a tip_link before the fingers");
  effector_joints_ = std::move(joints);
  tail_dim_ = static_cast<int>(tail_names.size());

  ActionSpace& s = action_space_;
  s.names = pose_action_names();
  s.names.insert(s.names.end(), tail_names.begin(), tail_names.end());
  s.dim = static_cast<int>(s.names.size());
  // dp can at most cross the workspace box; the 6D entries are unit-vector components.
  const Eigen::Vector3d extent = workspace_.extent();
  for (int i = 0; i < 3; ++i) {
    s.low.push_back(-extent[i]);
    s.high.push_back(extent[i]);
  }
  for (int i = 0; i < 6; ++i) {
    s.low.push_back(-1.0);
    s.high.push_back(1.0);
  }
  s.low.insert(s.low.end(), tail_low.begin(), tail_low.end());
  s.high.insert(s.high.end(), tail_high.begin(), tail_high.end());
}

std::vector<std::string> ArmEffector::effector_joint_names() const {
  std::vector<std::string> out;
  for (const auto& j : effector_joints_) out.push_back(j.name);
  return out;
}

std::vector<std::string> ArmEffector::state_names() const {
  std::vector<std::string> out;
  if (joint_state_) {
    out = chain_.joint_names();
    for (const auto& j : effector_joints_) out.push_back(j.name);
  } else {
    out = pose_state_names();
    const auto tail = eef_state_tail_names();
    out.insert(out.end(), tail.begin(), tail.end());
  }
  return out;
}

void ArmEffector::check_state(const RobotState& state, bool need_effector, const std::string& what) const {
  const std::string ctx = type_ + ": " + what;
  if (state.arm_q.size() != chain_.dof())
    throw Error(ctx, "arm_q has shape " + size_list(state.arm_q) + "; the chain " + chain_.root() + " -> " + chain_.tip() +
                         " has " + std::to_string(chain_.dof()) + " joints (" + join(chain_.joint_names(), ", ") + ")");
  for (Eigen::Index i = 0; i < state.arm_q.size(); ++i)
    if (!std::isfinite(state.arm_q[i]))
      throw Error(ctx, "arm_q[" + std::to_string(i) + "] (" + chain_.joints()[i].name + ") is not finite");
  const auto n = static_cast<Eigen::Index>(effector_joints_.size());
  if (state.effector_q.size() == 0 && !need_effector) return;
  if (state.effector_q.size() != n)
    throw Error(ctx, "effector_q has shape " + size_list(state.effector_q) + "; expected [" + std::to_string(n) + "] (" +
                         join(effector_joint_names(), ", ") + ")");
  for (Eigen::Index i = 0; i < n; ++i)
    if (!std::isfinite(state.effector_q[i]))
      throw Error(ctx, "effector_q[" + std::to_string(i) + "] (" + effector_joints_[i].name + ") is not finite");
}

Eigen::Isometry3d ArmEffector::tool_pose(const RobotState& state) const {
  check_state(state, false, "tool_pose");
  return chain_.forward(state.arm_q);
}

Eigen::VectorXd ArmEffector::encode_state(const RobotState& state) const {
  check_state(state, true, "encode_state");
  if (joint_state_) {
    Eigen::VectorXd out(state.arm_q.size() + state.effector_q.size());
    out << state.arm_q, state.effector_q;
    return out;
  }
  const PoseAction pose = pose_to_vector(chain_.forward(state.arm_q));
  const Eigen::VectorXd tail = eef_state_tail(state.effector_q);
  Eigen::VectorXd out(kPoseActionDim + tail.size());
  out << pose, tail;
  return out;
}

std::vector<EffectorCommand> ArmEffector::decode(const Eigen::MatrixXd& actions, const RobotState& current) const {
  return decode_chunk(actions, current, solve_ik_);
}

std::vector<EffectorCommand> ArmEffector::decode_poses(const Eigen::MatrixXd& actions, const RobotState& current) const {
  return decode_chunk(actions, current, false);
}

std::vector<EffectorCommand> ArmEffector::decode_chunk(const Eigen::MatrixXd& actions, const RobotState& current,
                                                       bool ik) const {
  check_action_chunk(actions, action_space_.names, type_ + ": decode");
  check_state(current, false, "decode");
  const Eigen::Isometry3d start = chain_.forward(current.arm_q);
  std::vector<DecodedPose> poses;
  try {
    poses = decode_pose_chunk(actions, start, relative_to_, workspace_);
  } catch (const Error& e) {
    throw e.with_context(type_ + ": decode");
  }

  std::vector<EffectorCommand> out(poses.size());
  // IK seeds: the measured joints, clamped into the URDF limits (so that even a "hold" command is
  // inside them), then each converged step's solution, so that a chunk stays on one IK branch.
  Eigen::VectorXd seed = chain_.clamp(current.arm_q);
  for (size_t k = 0; k < poses.size(); ++k) {
    EffectorCommand& cmd = out[k];
    cmd.target_pose = poses[k].pose;
    cmd.tool_pose = cmd.target_pose;
    cmd.clamped = poses[k].clamped;
    decode_tail(actions.row(static_cast<Eigen::Index>(k)).tail(tail_dim_).transpose(), cmd);
    if (ik) solve_step(cmd, seed);
    check_command(cmd, k);
  }
  return out;
}

void ArmEffector::solve_step(EffectorCommand& cmd, Eigen::VectorXd& seed) const {
  const IkResult r = chain_.inverse(cmd.target_pose, seed, ik_);
  cmd.ik_converged = r.converged;
  Eigen::VectorXd q = r.q.size() == chain_.dof() && r.q.allFinite() ? r.q : seed;
  Eigen::Isometry3d reached = chain_.forward(q);
  if (r.converged) {
    seed = q;  // tool_pose stays the exact target; FK(q) is within the IK tolerances of it
  } else {
    // Unreachable from the seed (out of reach, or blocked by the joint limits): the solver's best
    // effort when it keeps the TCP in the workspace, else hold the seed. tool_pose then reports where
    // these joints really put the tool, never the unreachable target. A failed step keeps the last
    // good seed so that one unreachable step does not derail the rest of the chunk.
    if (!in_workspace(reached.translation(), ik_.position_tolerance)) {
      q = seed;
      reached = chain_.forward(q);
    }
    cmd.tool_pose = reached;
  }
  cmd.arm_q = q;
  cmd.ik_position_error = (reached.translation() - cmd.target_pose.translation()).norm();
  cmd.ik_rotation_error = Eigen::AngleAxisd(reached.linear().transpose() * cmd.target_pose.linear()).angle();
}

bool ArmEffector::in_workspace(const Eigen::Vector3d& p, double tolerance) const {
  return (p.array() >= workspace_.min.array() - tolerance).all() && (p.array() <= workspace_.max.array() + tolerance).all();
}

void ArmEffector::check_command(const EffectorCommand& cmd, size_t step) const {
  // Defence in depth: every value was clamped or solved from finite input, so this never fires
  // unless a change upstream breaks that; a non-finite command must not reach a robot.
  const char* bad = nullptr;
  if (!cmd.tool_pose.matrix().allFinite()) bad = "tool_pose";
  else if (!cmd.target_pose.matrix().allFinite()) bad = "target_pose";
  else if (!cmd.arm_q.allFinite()) bad = "arm_q";
  else if (!cmd.effector_q.allFinite()) bad = "effector_q";
  else if (!std::isfinite(cmd.gripper_width)) bad = "gripper_width";
  if (bad) throw Error(type_ + ": decode", "action step " + std::to_string(step) + ": the command's " + bad + " is not finite");
}

Eigen::VectorXd ArmEffector::encode_action(const EffectorCommand& target, const RobotState& reference) const {
  check_state(reference, false, "encode_action");
  if (!target.tool_pose.matrix().allFinite()) throw Error(type_ + ": encode_action", "target tool_pose is not finite");
  const PoseAction pose = pose_action_between(chain_.forward(reference.arm_q), target.tool_pose);
  const Eigen::VectorXd tail = encode_tail(target);
  Eigen::VectorXd out(kPoseActionDim + tail.size());
  out << pose, tail;
  return out;
}

ConfigNode ArmEffector::decoding_config() const {
  ConfigNode out = ConfigNode::map(config_.loc());
  for (const char* key : {"root_link", "tip_link", "state", "relative_to", "workspace_min", "workspace_max"})
    out.set(key, config_.at(key), config_.key_loc(key));
  return out;
}

std::string ArmEffector::summary() const {
  std::ostringstream os;
  const auto& n = action_space_.names;
  os << action_space_.dim << "-D actions [dx dy dz r6d_0..r6d_5";
  if (tail_dim_ == 1) os << " " << n.back();
  else if (tail_dim_ > 1) os << " " << n[kPoseActionDim] << ".." << n.back();
  os << "] relative to " << relative_to_name(relative_to_) << "; state " << (joint_state_ ? "joint" : "eef") << " "
     << state_dim() << "-D; chain " << chain_.root() << " -> " << chain_.tip() << " (" << chain_.dof() << " DoF); "
     << effector_summary() << "; IK " << (solve_ik_ ? "on" : "off") << "; " << urdf_path_;
  return os.str();
}

}  // namespace vtla::effectors
