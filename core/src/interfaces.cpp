// Out-of-line virtual destructors: the vtables and typeinfo of the four interfaces live here, once,
// in libvtla_core, so dynamic_cast and exceptions work across plugin libraries. Also the defaults of
// the interfaces' optional virtuals.
#include "vtla/core/action_head.hpp"
#include "vtla/core/encoder.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/core/fusion.hpp"
#include "vtla/core/plugin.hpp"

namespace vtla {

Encoder::~Encoder() = default;
Fusion::~Fusion() = default;
ActionHead::~ActionHead() = default;
EndEffector::~EndEffector() = default;
PluginHost::~PluginHost() = default;

TactileForm Encoder::tactile_form(const std::string&) const { return TactileForm::Image; }

LoadReport Encoder::load_weights(const TensorMap& tensors, bool strict) { return load_state_dict(tensors, strict); }

std::vector<EffectorCommand> EndEffector::decode_poses(const Eigen::MatrixXd& actions, const RobotState& current) const {
  std::vector<EffectorCommand> out = decode(actions, current);
  for (auto& c : out) {
    c.arm_q.resize(0);
    c.ik_converged = false;
    c.tool_pose = c.target_pose;  // without joint targets the tool is commanded to the target itself
    c.ik_position_error = c.ik_rotation_error = 0.0;
  }
  return out;
}

ConfigNode EndEffector::decoding_config() const { return ConfigNode::map(); }

}  // namespace vtla
