// vtla robot info|fk|ik URDF: links, joints, limits and chains; forward and inverse kinematics.
#include <cmath>
#include <iomanip>
#include <iostream>

#include "commands.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/kinematics.hpp"

namespace vtla::cli {

namespace {

void print_info(const RobotModel& m) {
  std::cout << "robot " << m.name() << " (" << m.source() << ")\n";
  std::cout << "root link: " << m.root_link() << "\n";
  std::cout << "links (" << m.links().size() << "):\n";
  for (const auto& l : m.links())
    std::cout << "  " << l.name << (l.parent_joint.empty() ? "" : "  <- " + l.parent_joint) << "  mass " << l.mass << " kg\n";
  std::cout << "joints (" << m.joints().size() << "):\n";
  for (const auto& j : m.joints()) {
    std::cout << "  " << std::left << std::setw(24) << j.name << std::setw(11) << joint_type_name(j.type) << j.parent_link
              << " -> " << j.child_link;
    if (j.has_limits) std::cout << "  limits [" << j.lower << ", " << j.upper << "]";
    if (j.velocity > 0) std::cout << "  vel " << j.velocity;
    if (j.effort > 0) std::cout << "  effort " << j.effort;
    if (!j.mimic_joint.empty()) std::cout << "  mimics " << j.mimic_joint;
    std::cout << "\n";
  }
  std::cout << "chains (root -> leaf, movable joints):\n";
  for (const auto& leaf : m.leaf_links()) {
    KinematicChain c = m.chain(leaf);
    std::cout << "  " << c.root() << " -> " << leaf << "  (" << c.dof() << " DoF)";
    for (const auto& n : c.joint_names()) std::cout << " " << n;
    std::cout << "\n";
  }
}

Eigen::VectorXd to_vector(const std::vector<double>& v) { return Eigen::Map<const Eigen::VectorXd>(v.data(), v.size()); }

}  // namespace

void add_robot_command(CLI::App& app) {
  auto* cmd = app.add_subcommand("robot", "Inspect a URDF: info, forward and inverse kinematics");
  cmd->require_subcommand(1);

  auto urdf = std::make_shared<std::string>();
  auto tip = std::make_shared<std::string>();
  auto root = std::make_shared<std::string>();
  auto q = std::make_shared<std::string>();
  auto pose = std::make_shared<std::string>();
  auto seed = std::make_shared<std::string>();

  auto* info = cmd->add_subcommand("info", "Links, joints, limits and chains");
  info->add_option("urdf", *urdf, "URDF file")->required();
  info->callback([urdf] { print_info(RobotModel::from_file(*urdf)); });

  auto* fk = cmd->add_subcommand("fk", "4x4 pose of --tip in the root frame at joint values --q");
  fk->add_option("urdf", *urdf, "URDF file")->required();
  fk->add_option("--tip", *tip, "Tip link")->required();
  fk->add_option("--root", *root, "Root link (default: the model root)");
  fk->add_option("--q", *q, "Joint values a,b,c,... (chain order, rad or m)")->required();
  fk->callback([urdf, tip, root, q] {
    KinematicChain chain = RobotModel::from_file(*urdf).chain(*tip, *root);
    Eigen::VectorXd qv = to_vector(parse_number_list(*q, "--q"));
    if (qv.size() != chain.dof())
      throw Error("--q", "has " + std::to_string(qv.size()) + " values; chain " + chain.root() + " -> " + chain.tip() +
                             " has " + std::to_string(chain.dof()) + " joints");
    Eigen::Matrix4d T = chain.forward(qv).matrix();
    std::cout << std::fixed << std::setprecision(6);
    for (int r = 0; r < 4; ++r) {
      for (int c = 0; c < 4; ++c) std::cout << (c ? " " : "") << std::setw(10) << T(r, c);
      std::cout << "\n";
    }
  });

  auto* ik = cmd->add_subcommand("ik", "Joint values that put --tip at --pose (damped least squares)");
  ik->add_option("urdf", *urdf, "URDF file")->required();
  ik->add_option("--tip", *tip, "Tip link")->required();
  ik->add_option("--root", *root, "Root link (default: the model root)");
  ik->add_option("--pose", *pose, "Target x,y,z,qw,qx,qy,qz in the root frame")->required();
  ik->add_option("--seed", *seed, "Initial joint values a,b,c,...");
  ik->callback([urdf, tip, root, pose, seed] {
    KinematicChain chain = RobotModel::from_file(*urdf).chain(*tip, *root);
    std::vector<double> p = parse_number_list(*pose, "--pose");
    if (p.size() != 7) throw Error("--pose", "needs 7 values x,y,z,qw,qx,qy,qz, got " + std::to_string(p.size()));
    Eigen::Quaterniond quat(p[3], p[4], p[5], p[6]);
    if (quat.norm() < 1e-9) throw Error("--pose", "quaternion has zero norm");
    Eigen::Isometry3d target = Eigen::Isometry3d::Identity();
    target.linear() = quat.normalized().toRotationMatrix();
    target.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    Eigen::VectorXd seed_q;
    if (!seed->empty()) {
      seed_q = to_vector(parse_number_list(*seed, "--seed"));
      if (seed_q.size() != chain.dof())
        throw Error("--seed", "has " + std::to_string(seed_q.size()) + " values; the chain has " + std::to_string(chain.dof()));
    }
    IkResult r = chain.inverse(target, seed_q);
    if (!r.converged)
      throw Error("ik", "no solution for " + chain.tip() + ": " + r.message + " (position error " +
                            std::to_string(r.position_error) + " m, rotation error " + std::to_string(r.rotation_error) + " rad)");
    std::cout << std::fixed << std::setprecision(6);
    for (int i = 0; i < r.q.size(); ++i) std::cout << (i ? "," : "") << r.q[i];
    std::cout << "\n";
    std::cerr << "converged in " << r.iterations << " iterations; position error " << std::scientific << r.position_error
              << " m, rotation error " << r.rotation_error << " rad\n";
  });
}

}  // namespace vtla::cli
