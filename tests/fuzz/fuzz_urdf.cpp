// Fuzz target: a URDF as RobotModel::from_string parses it (urdfdom, then the SDK's own checks),
// then the chains the effectors build on it: root -> each leaf link (and from the leaf's
// grandparent), forward kinematics and the Jacobian at the clamped zero pose, and a short IK solve
// back to that pose. Every pose and Jacobian entry must be finite for finite joint values.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include <console_bridge/console.h>

#include "fuzz_support.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/kinematics.hpp"

namespace {

void exercise(const vtla::KinematicChain& chain) {
  const Eigen::VectorXd q = chain.clamp(Eigen::VectorXd::Zero(chain.dof()));
  if (!chain.within_limits(q)) throw std::logic_error("clamp() result is outside the joint limits");
  const Eigen::Isometry3d tip = chain.forward(q);
  const Eigen::MatrixXd J = chain.jacobian(q);
  if (!tip.matrix().allFinite() || !J.allFinite())
    throw std::logic_error("non-finite pose or Jacobian at finite joint values on " + chain.root() + " -> " + chain.tip());
  (void)chain.reach();
  vtla::IkOptions ik;
  ik.max_iterations = 20;
  ik.restarts = 1;
  (void)chain.inverse(tip, q, ik);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  // urdfdom logs every parse error to stderr besides returning it; the Error carries the reason.
  static const bool quiet = (console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE), true);
  (void)quiet;
  try {
    const vtla::RobotModel model =
        vtla::RobotModel::from_string(std::string(reinterpret_cast<const char*>(data), size), "fuzz.urdf");
    // The link two joints above `name`, or "" when the chain to it is shorter.
    auto grandparent = [&](const std::string& name) -> std::string {
      std::string link = name;
      for (int up = 0; up < 2; ++up) {
        const vtla::LinkInfo* info = nullptr;
        for (const vtla::LinkInfo& l : model.links())
          if (l.name == link) info = &l;
        if (!info || info->parent_joint.empty()) return "";
        link = model.joint(info->parent_joint).parent_link;
      }
      return link;
    };
    int chains = 0;
    for (const std::string& leaf : model.leaf_links()) {
      if (++chains > 8) break;
      for (const std::string& root : {std::string(), grandparent(leaf)}) {
        try {
          exercise(model.chain(leaf, root));
        } catch (const vtla::Error&) {
          // Floating/planar joints on the path are refused when the chain is built.
        }
      }
    }
    for (const vtla::JointInfo& j : model.joints()) (void)model.joint(j.name);
  } catch (const vtla::Error&) {
    // A refusal with a message is the expected answer to a hostile file.
  }
  return 0;
}
