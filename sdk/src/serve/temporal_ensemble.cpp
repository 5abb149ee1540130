// ACT's temporal ensembling of overlapping chunks' commands (vtla/serve/temporal_ensemble.hpp).
#include "vtla/serve/temporal_ensemble.hpp"

#include <cmath>
#include <string>

#include "vtla/core/error.hpp"

namespace vtla {

std::vector<double> ensemble_weights(size_t n, double m) {
  if (!(m >= 0) || !std::isfinite(m)) throw Error("temporal ensemble", "m must be a finite number >= 0, got " + std::to_string(m));
  std::vector<double> w(n);
  double sum = 0;
  for (size_t i = 0; i < n; ++i) sum += (w[i] = std::exp(-m * static_cast<double>(i)));
  for (double& x : w) x /= sum;
  return w;
}

namespace {

void check_width(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const char* what) {
  if (a.size() != b.size())
    throw Error("temporal ensemble", std::string(what) + " of the blended commands differ in width: " + std::to_string(a.size()) +
                                         " and " + std::to_string(b.size()));
}

}  // namespace

EffectorCommand blend_commands(const std::vector<EffectorCommand>& commands, const std::vector<double>& weights) {
  if (commands.empty()) throw Error("temporal ensemble", "no commands to blend");
  if (weights.size() != commands.size())
    throw Error("temporal ensemble", std::to_string(weights.size()) + " weights for " + std::to_string(commands.size()) + " commands");
  double sum = 0;
  for (double w : weights) {
    if (!(w >= 0) || !std::isfinite(w)) throw Error("temporal ensemble", "a weight is negative or not finite");
    sum += w;
  }
  if (!(sum > 0)) throw Error("temporal ensemble", "the weights sum to 0");
  if (commands.size() == 1) return commands[0];
  const EffectorCommand& first = commands[0];
  EffectorCommand out;
  out.arm_q = Eigen::VectorXd::Zero(first.arm_q.size());
  out.effector_q = Eigen::VectorXd::Zero(first.effector_q.size());
  out.ik_converged = true;
  out.clamped = false;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector4d q = Eigen::Vector4d::Zero();  // (w, x, y, z)
  const Eigen::Quaterniond q0(first.tool_pose.rotation());
  double g = 0;
  for (size_t i = 0; i < commands.size(); ++i) {
    const EffectorCommand& c = commands[i];
    const double w = weights[i] / sum;
    check_width(first.arm_q, c.arm_q, "arm_q");
    check_width(first.effector_q, c.effector_q, "effector_q");
    p += w * c.tool_pose.translation();
    Eigen::Quaterniond qi(c.tool_pose.rotation());
    if (qi.dot(q0) < 0) qi.coeffs() = -qi.coeffs();  // the hemisphere of the first
    q += w * Eigen::Vector4d(qi.w(), qi.x(), qi.y(), qi.z());
    g += w * c.gripper_width;
    if (c.arm_q.size()) out.arm_q += w * c.arm_q;
    if (c.effector_q.size()) out.effector_q += w * c.effector_q;
    out.ik_converged = out.ik_converged && c.ik_converged;
    out.clamped = out.clamped || c.clamped;
  }
  if (!(q.norm() > 1e-12)) throw Error("temporal ensemble", "the blended rotations cancel out (opposite rotations)");
  q.normalize();
  out.tool_pose = Eigen::Isometry3d::Identity();
  out.tool_pose.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
  out.tool_pose.translation() = p;
  out.target_pose = out.tool_pose;  // the blend is the new target; a blend of arm_q reaches it only approximately
  out.gripper_width = g;
  return out;
}

}  // namespace vtla
