// end_effector.dexterous_hand: 25-D actions [dx, dy, dz, r6d_0..r6d_5, 16 hand joints] (OmniVTLA
// §3: "3 relative positions, 6 relative angles, 16 absolute joint positions"). The pose part is the
// shared relative pose action (vtla/core/pose_action.hpp); each hand joint is an absolute position
// clamped to its URDF limits. The action width follows the hand: 9 + number of hand joints.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "../common/arm_effector.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/plugin.hpp"

namespace {

using vtla::effectors::ArmEffector;

bool movable(vtla::JointType t) {
  return t == vtla::JointType::Revolute || t == vtla::JointType::Continuous || t == vtla::JointType::Prismatic;
}

class DexterousHand : public ArmEffector {
 public:
  explicit DexterousHand(const vtla::PluginArgs& args) : ArmEffector(args) {
    std::vector<std::string> names = config_.at("hand_joints").as_string_list();
    const auto arm = chain_.joint_names();
    if (names.empty()) {
      // Every independent movable joint that is not part of the arm, in URDF order.
      for (const auto& j : model_.joints())
        if (movable(j.type) && j.mimic_joint.empty() && std::find(arm.begin(), arm.end(), j.name) == arm.end())
          names.push_back(j.name);
      if (names.empty())
        throw vtla::Error(where("hand_joints"), urdf_path_ + " has no movable joints besides the arm chain " +
                                                    chain_.root() + " -> " + chain_.tip());
    }
    std::vector<vtla::JointInfo> joints;
    std::vector<double> low, high;
    for (const auto& name : names) {
      const vtla::JointInfo& j = joint_for(name, "hand_joints");
      if (!movable(j.type))
        throw vtla::Error(where("hand_joints"), "hand joint '" + name + "' is " + vtla::joint_type_name(j.type) +
                                                    ", not a movable joint");
      if (!j.mimic_joint.empty())
        throw vtla::Error(where("hand_joints"), "hand joint '" + name + "' mimics '" + j.mimic_joint +
                                                    "'; list only independently actuated joints");
      for (const auto& other : joints)
        if (other.name == name) throw vtla::Error(where("hand_joints"), "hand joint '" + name + "' is listed twice");
      joints.push_back(j);
      // Continuous joints have no limits: they pass through unclamped.
      low.push_back(j.has_limits ? j.lower : -std::numeric_limits<double>::infinity());
      high.push_back(j.has_limits ? j.upper : std::numeric_limits<double>::infinity());
    }
    low_ = Eigen::Map<const Eigen::VectorXd>(low.data(), static_cast<Eigen::Index>(low.size()));
    high_ = Eigen::Map<const Eigen::VectorXd>(high.data(), static_cast<Eigen::Index>(high.size()));
    set_effector("hand_joints", joints, names, low, high);
  }

 protected:
  void decode_tail(const Eigen::VectorXd& tail, vtla::EffectorCommand& cmd) const override {
    cmd.effector_q = tail.cwiseMax(low_).cwiseMin(high_);
    if (cmd.effector_q != tail) cmd.clamped = true;
    cmd.gripper_width = 0.0;  // hands have no single opening width
  }

  Eigen::VectorXd encode_tail(const vtla::EffectorCommand& target) const override {
    if (target.effector_q.size() != low_.size())
      throw vtla::Error(type_ + ": encode_action", "target effector_q has shape " +
                                                       vtla::shape_string({target.effector_q.size()}) + "; expected [" +
                                                       std::to_string(low_.size()) + "] hand joints");
    if (!target.effector_q.allFinite())
      throw vtla::Error(type_ + ": encode_action", "target effector_q is not finite");
    return target.effector_q;
  }

  Eigen::VectorXd eef_state_tail(const Eigen::VectorXd& effector_q) const override { return effector_q; }
  std::vector<std::string> eef_state_tail_names() const override { return effector_joint_names(); }

  std::string effector_summary() const override {
    std::ostringstream os;
    os << low_.size() << " hand joints " << effector_joints_.front().name << ".." << effector_joints_.back().name;
    return os.str();
  }

 private:
  Eigen::VectorXd low_, high_;
};

constexpr VtlaParamSpec kParams[] = {
    VTLA_ARM_EFFECTOR_PARAMS("robots/ur5_hand.urdf", "palm_center"),
    vtla::Param("hand_joints", "string_list")
        .def("[]")
        .doc("hand joints in action order (absolute positions); empty: every non-mimic movable joint off the arm "
             "chain, in URDF order (16 for ur5_hand.urdf)"),
};

const VtlaFactory kFactories[] = {
    vtla::make_factory<vtla::EndEffector, DexterousHand>(
        "end_effector.dexterous_hand", "1.0.0",
        "25-D relative EEF pose (dp, 6D rotation) + 16 absolute hand joints; URDF limits, workspace, optional IK",
        kParams),
};

}  // namespace

VTLA_DEFINE_PLUGIN("dexterous_hand", kFactories)
