// end_effector.parallel_gripper: 10-D actions [dx, dy, dz, r6d_0..r6d_5, gripper] (OmniVTLA §3:
// "3 relative positions, 6 relative angles, 1 gripper state"). The pose part is the shared relative
// pose action (vtla/core/pose_action.hpp); `gripper` is the absolute opening width in metres,
// clamped to [0, the sum of the finger joints' URDF strokes].
#include <algorithm>
#include <cmath>
#include <sstream>

#include "../common/arm_effector.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"

namespace {

using vtla::effectors::ArmEffector;

class ParallelGripper : public ArmEffector {
 public:
  explicit ParallelGripper(const vtla::PluginArgs& args) : ArmEffector(args) {
    const vtla::ConfigNode& names_node = config_.at("finger_joints");
    const std::vector<std::string> names = names_node.as_string_list();
    if (names.empty()) throw vtla::Error(where("finger_joints"), "needs at least one finger joint");
    std::vector<vtla::JointInfo> joints;
    for (const auto& name : names) {
      const vtla::JointInfo& j = joint_for(name, "finger_joints");
      if (j.type != vtla::JointType::Prismatic || !j.has_limits)
        throw vtla::Error(where("finger_joints"), "finger joint '" + name + "' is " + vtla::joint_type_name(j.type) +
                                                      (j.has_limits ? "" : " without limits") +
                                                      "; a parallel gripper's fingers are prismatic joints with limits");
      for (const auto& other : joints)
        if (other.name == name) throw vtla::Error(where("finger_joints"), "finger joint '" + name + "' is listed twice");
      joints.push_back(j);
      // The opening is the sum of every listed finger's travel from its closed (lower) limit.
      max_width_ += j.upper - j.lower;
    }
    if (!(max_width_ > 0.0))
      throw vtla::Error(where("finger_joints"), "the finger joints' limits give no opening (max width 0 m)");
    set_effector("finger_joints", joints, {"gripper"}, {0.0}, {max_width_});
  }

 protected:
  void decode_tail(const Eigen::VectorXd& tail, vtla::EffectorCommand& cmd) const override {
    const double w = tail[0];
    const double c = std::min(std::max(w, 0.0), max_width_);
    if (c != w) cmd.clamped = true;
    cmd.gripper_width = c;
    // Each finger takes its share of the opening in proportion to its stroke (equal for a
    // symmetric gripper), so that sum(q - lower) == width.
    cmd.effector_q.resize(static_cast<Eigen::Index>(effector_joints_.size()));
    for (size_t i = 0; i < effector_joints_.size(); ++i) {
      const auto& j = effector_joints_[i];
      cmd.effector_q[static_cast<Eigen::Index>(i)] = j.lower + c * (j.upper - j.lower) / max_width_;
    }
  }

  Eigen::VectorXd encode_tail(const vtla::EffectorCommand& target) const override {
    if (!std::isfinite(target.gripper_width))
      throw vtla::Error(type_ + ": encode_action", "target gripper_width is not finite");
    return Eigen::VectorXd::Constant(1, target.gripper_width);
  }

  Eigen::VectorXd eef_state_tail(const Eigen::VectorXd& effector_q) const override {
    double width = 0.0;
    for (size_t i = 0; i < effector_joints_.size(); ++i)
      width += effector_q[static_cast<Eigen::Index>(i)] - effector_joints_[i].lower;
    return Eigen::VectorXd::Constant(1, width);
  }

  std::vector<std::string> eef_state_tail_names() const override { return {"width"}; }

  std::string effector_summary() const override {
    std::ostringstream os;
    os << "fingers ";
    for (size_t i = 0; i < effector_joints_.size(); ++i) os << (i ? "+" : "") << effector_joints_[i].name;
    os << ", max width " << max_width_ << " m";
    return os.str();
  }

 private:
  double max_width_ = 0.0;
};

constexpr VtlaParamSpec kParams[] = {
    VTLA_ARM_EFFECTOR_PARAMS("robots/ur5_gripper.urdf", "tcp"),
    vtla::Param("finger_joints", "string_list")
        .def("[left_finger_joint, right_finger_joint]")
        .doc("prismatic finger joints whose travel from their lower limit adds up to the opening width"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::EndEffector, ParallelGripper>(
        "end_effector.parallel_gripper", "1.0.0",
        "10-D relative EEF pose (dp, 6D rotation) + absolute gripper width; URDF limits, workspace, optional IK",
        kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("parallel_gripper", kFactories)
