// Embedding the SDK in robot software: load plugins, compose a variant from YAML, and turn an
// action chunk into clamped robot commands (tool pose + IK joint targets + gripper width).
//   embed_app CONFIG.yaml
#include <iostream>

#include "vtla/vtla.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: embed_app CONFIG.yaml\n";
    return 2;
  }
  try {
    vtla::PluginRegistry registry;
    registry.load_default();
    vtla::Composition policy = vtla::Composition::compose(vtla::load_config(argv[1]), registry);
    const vtla::EndEffector& ee = *policy.end_effector();
    std::cout << "composed " << policy.name() << ": " << ee.summary() << "\n";

    // The robot at a home configuration facing the table (+x, inside the variant's workspace, tool
    // down); a chunk that moves the tool 2 cm up and opens to 5 cm.
    vtla::RobotState state;
    state.arm_q = Eigen::VectorXd::Zero(ee.arm_chain().dof());
    state.arm_q << 3.14159, -1.5708, 1.5708, -1.5708, -1.5708, 0;
    state.effector_q = Eigen::VectorXd::Zero(static_cast<int>(ee.effector_joint_names().size()));
    Eigen::MatrixXd chunk = Eigen::MatrixXd::Zero(2, ee.action_space().dim);
    for (int h = 0; h < 2; ++h) {
      chunk.row(h).segment<6>(3) << 1, 0, 0, 0, 1, 0;  // identity relative rotation (6D)
      chunk(h, 2) = 0.01 * (h + 1);
      chunk(h, ee.action_space().dim - 1) = 0.05;
    }
    for (const auto& cmd : ee.decode(chunk, state))
      std::cout << "tool z " << cmd.tool_pose.translation().z() << "  gripper " << cmd.gripper_width
                << "  ik " << (cmd.ik_converged ? "ok" : "failed") << "\n";
  } catch (const vtla::Error& e) {
    std::cerr << "embed_app: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
