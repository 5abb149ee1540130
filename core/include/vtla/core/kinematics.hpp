#pragma once
// Robot models from URDF (urdfdom) and kinematic chains over them (Eigen): forward kinematics,
// geometric Jacobian, damped-least-squares inverse kinematics, joint-limit clamping.
// No LibTorch here: the simulator, the effectors and the CLI share this.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vtla/core/export.hpp"

namespace vtla {

enum class JointType { Fixed, Revolute, Continuous, Prismatic, Floating, Planar, Unknown };
VTLA_CORE_API const char* joint_type_name(JointType t);

struct VTLA_CORE_API JointInfo {
  std::string name;
  JointType type = JointType::Fixed;
  std::string parent_link;
  std::string child_link;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // parent link -> joint frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();           // in the joint frame, unit length
  bool has_limits = false;  // revolute/prismatic with <limit>; continuous: false
  double lower = 0.0, upper = 0.0;  // [rad] or [m]
  double velocity = 0.0, effort = 0.0;
  std::string mimic_joint;  // non-empty when <mimic joint=...>
  double mimic_multiplier = 1.0, mimic_offset = 0.0;
};

struct VTLA_CORE_API LinkInfo {
  std::string name;
  std::string parent_joint;  // empty for the root
  double mass = 0.0;
  bool has_visual = false, has_collision = false;
};

// rotation_weight = 0 gives position-only IK (the orientation is then neither driven nor checked),
// for chains with fewer than 6 joints such as a finger.
struct VTLA_CORE_API IkOptions {
  int max_iterations = 300;
  // dq = J^T (J J^T + (lambda^2 + |e|^2 / 2) I)^-1 e: `damping` is lambda, the floor of an
  // error-adaptive damping (Sugihara 2011) that is heavy far from the target and ~lambda near it.
  double damping = 1e-3;
  double position_tolerance = 1e-5; // [m]
  double rotation_tolerance = 1e-4; // [rad]
  double rotation_weight = 1.0;     // weight of orientation error against position error
  double max_step = 0.2;            // max joint change per iteration [rad or m]
  int restarts = 16;                // random restarts within limits when the seed does not converge
  uint64_t seed = 0;                // for restarts (deterministic)
  bool respect_limits = true;       // clamp every iterate to the joint limits
};

struct VTLA_CORE_API IkResult {
  Eigen::VectorXd q;
  bool converged = false;
  double position_error = 0.0;  // [m]
  double rotation_error = 0.0;  // [rad]
  int iterations = 0;  // damped-least-squares steps over all attempts (seed + restarts)
  int attempts = 0;    // 1 + the random restarts that were tried
  std::string message;  // why it failed, e.g. "target 1.9 m from base exceeds reach 1.0 m"
};

// A serial chain root -> tip through the model's joints. Only movable joints (revolute, continuous,
// prismatic) are degrees of freedom; fixed joints fold into the transforms. A <mimic> joint is kept as
// an independent degree of freedom here (its coupling is in JointInfo for callers that want it).
// Floating and planar joints on the path are rejected when the chain is built.
class VTLA_CORE_API KinematicChain {
 public:
  KinematicChain() = default;
  const std::string& root() const { return root_; }
  const std::string& tip() const { return tip_; }
  int dof() const { return static_cast<int>(joints_.size()); }
  const std::vector<JointInfo>& joints() const { return joints_; }  // movable joints, root to tip
  std::vector<std::string> joint_names() const;
  Eigen::VectorXd lower() const;  // -inf for unlimited joints
  Eigen::VectorXd upper() const;  // +inf for unlimited joints

  // Tip pose in the root frame. Throws Error when q has the wrong size or is not finite.
  Eigen::Isometry3d forward(const Eigen::VectorXd& q) const;
  // Geometric Jacobian at the tip in the root frame, rows [v; w] (6 x dof).
  Eigen::MatrixXd jacobian(const Eigen::VectorXd& q) const;
  // Damped least squares from `seed` (empty: mid-range), then random restarts.
  IkResult inverse(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed = {},
                   const IkOptions& options = {}) const;

  Eigen::VectorXd clamp(const Eigen::VectorXd& q) const;  // to [lower, upper]
  bool within_limits(const Eigen::VectorXd& q, double tolerance = 0.0) const;
  double reach() const;  // upper bound on |tip - root| (sum of link offsets), for quick rejection

 private:
  friend class RobotModel;
  std::string root_, tip_;
  std::vector<JointInfo> joints_;
  // Fixed transform before each movable joint (from the previous movable joint's frame), plus the
  // trailing fixed transform to the tip: size dof()+1.
  std::vector<Eigen::Isometry3d> segments_;

  void check_q(const Eigen::VectorXd& q, const char* what) const;  // size + finiteness, or Error
  // Tip pose; fills the geometric Jacobian too when J is non-null. q is assumed checked.
  Eigen::Isometry3d evaluate(const Eigen::VectorXd& q, Eigen::MatrixXd* J) const;
  Eigen::VectorXd mid_range() const;
};

// A parsed URDF. links() and joints() are in depth-first order from the root, siblings ordered by the
// name of the joint leading to them, so the order is deterministic and, for serial arms, root to tip.
class VTLA_CORE_API RobotModel {
 public:
  static RobotModel from_file(const std::string& urdf_path);
  static RobotModel from_string(const std::string& urdf_xml, const std::string& source_name = "<string>");

  const std::string& name() const { return name_; }
  const std::string& source() const { return source_; }
  const std::string& root_link() const { return root_link_; }
  const std::vector<LinkInfo>& links() const { return links_; }
  const std::vector<JointInfo>& joints() const { return joints_; }
  const JointInfo& joint(const std::string& name) const;  // throws Error listing joints
  bool has_link(const std::string& name) const;
  std::vector<std::string> leaf_links() const;

  // Chain between two links (root defaults to the model root). Throws Error naming the links when
  // either is missing or `tip` is not below `root`.
  KinematicChain chain(const std::string& tip, const std::string& root = "") const;

 private:
  std::string name_, source_, root_link_;
  std::vector<LinkInfo> links_;
  std::vector<JointInfo> joints_;
};

}  // namespace vtla
