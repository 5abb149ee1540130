#include "vtla/core/kinematics.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <random>
#include <sstream>

#include <Eigen/Cholesky>
#include <urdf_parser/urdf_parser.h>

#include "vtla/core/error.hpp"
#include "vtla/core/rotation6d.hpp"  // Vector6d
#include "vtla/core/urdf_limits.hpp"

namespace vtla {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

std::string join_names(const std::vector<std::string>& names, size_t max_shown = 64) {
  std::string out;
  for (size_t i = 0; i < names.size() && i < max_shown; ++i) {
    if (i) out += ", ";
    out += names[i];
  }
  if (names.size() > max_shown) out += ", ... (" + std::to_string(names.size() - max_shown) + " more)";
  return out;
}

std::string fmt(double v, int precision = 4) {
  std::ostringstream os;
  os << std::setprecision(precision) << v;
  return os.str();
}

JointType convert_type(int t) {
  switch (t) {
    case urdf::Joint::REVOLUTE: return JointType::Revolute;
    case urdf::Joint::CONTINUOUS: return JointType::Continuous;
    case urdf::Joint::PRISMATIC: return JointType::Prismatic;
    case urdf::Joint::FLOATING: return JointType::Floating;
    case urdf::Joint::PLANAR: return JointType::Planar;
    case urdf::Joint::FIXED: return JointType::Fixed;
    default: return JointType::Unknown;
  }
}

bool is_movable(JointType t) {
  return t == JointType::Revolute || t == JointType::Continuous || t == JointType::Prismatic;
}

Eigen::Isometry3d convert_pose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Eigen::Quaterniond quat(w, x, y, z);
  quat.normalize();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = quat.toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

// Motion of one movable joint by q in its own frame.
Eigen::Isometry3d joint_motion(const JointInfo& j, double q) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (j.type == JointType::Prismatic) {
    M.translation() = j.axis * q;
  } else {
    M.linear() = Eigen::AngleAxisd(q, j.axis).toRotationMatrix();
  }
  return M;
}

// Rotation vector (angle * axis) of R, angle in [0, pi]. Robust at both small angles and near pi.
Eigen::Vector3d rotation_log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(R).normalized());
  return aa.angle() * aa.axis();
}

// A uniform double in [0, 1) from 53 random bits: std::uniform_real_distribution is
// implementation-defined, and restarts are meant to be reproducible across standard libraries.
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

}  // namespace

const char* joint_type_name(JointType t) {
  switch (t) {
    case JointType::Fixed: return "fixed";
    case JointType::Revolute: return "revolute";
    case JointType::Continuous: return "continuous";
    case JointType::Prismatic: return "prismatic";
    case JointType::Floating: return "floating";
    case JointType::Planar: return "planar";
    case JointType::Unknown: break;
  }
  return "unknown";
}

// ------------------------------------------------------------------------------------------------
// RobotModel

RobotModel RobotModel::from_file(const std::string& urdf_path) {
  return from_string(read_urdf_file(urdf_path), urdf_path);
}

RobotModel RobotModel::from_string(const std::string& urdf_xml, const std::string& source_name) {
  const std::string ctx = "URDF '" + source_name + "'";
  if (urdf_xml.find_first_not_of(" \t\r\n") == std::string::npos) throw Error(ctx, "the document is empty");
  check_urdf_limits(urdf_xml, source_name);  // before tinyxml builds a DOM node per element

  urdf::ModelInterfaceSharedPtr model;
  // urdfdom links each link to its children with shared_ptrs, so a joint cycle (a link that is its
  // own ancestor) would keep those links alive after the model is gone: cut every link's child
  // references when leaving, whatever the outcome.
  struct CutTree {
    urdf::ModelInterfaceSharedPtr& model;
    ~CutTree() {
      if (!model) return;
      for (auto& entry : model->links_) {
        if (!entry.second) continue;
        entry.second->child_links.clear();
        entry.second->child_joints.clear();
      }
    }
  } cut_tree{model};
  try {
    model = urdf::parseURDF(urdf_xml);
  } catch (const std::exception& e) {
    throw Error(ctx, std::string("urdfdom failed: ") + e.what());
  }
  if (!model) {
    throw Error(ctx, "urdfdom could not parse the robot description (malformed XML, missing "
                     "<robot>, a joint without parent/child, or several root links; urdfdom's log "
                     "above names the element)");
  }
  if (!model->getRoot()) throw Error(ctx, "the robot has no root link");

  RobotModel out;
  out.name_ = model->getName();
  out.source_ = source_name;
  out.root_link_ = model->getRoot()->name;

  // Depth-first from the root, children ordered by the name of their joint: deterministic (urdfdom
  // keeps links and joints in std::maps and drops document order), and root-to-tip for serial arms.
  // A joint is listed when its child link is visited, so each finger's joints stay together.
  auto convert_joint = [&](const urdf::Joint& uj) {
    JointInfo j;
    j.name = uj.name;
    j.type = convert_type(uj.type);
    j.parent_link = uj.parent_link_name;
    j.child_link = uj.child_link_name;
    j.origin = convert_pose(uj.parent_to_joint_origin_transform);
    const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
    if (is_movable(j.type) || j.type == JointType::Planar) {
      const double n = axis.norm();
      if (!(n > 1e-12) || !axis.allFinite()) throw Error(ctx, "joint '" + j.name + "' has a zero or invalid axis");
      j.axis = axis / n;
    }
    if (uj.limits) {
      j.velocity = uj.limits->velocity;
      j.effort = uj.limits->effort;
      if (j.type == JointType::Revolute || j.type == JointType::Prismatic) {
        j.has_limits = true;
        j.lower = uj.limits->lower;
        j.upper = uj.limits->upper;
        if (!(j.lower <= j.upper))
          throw Error(ctx, "joint '" + j.name + "' has lower limit " + fmt(j.lower) + " above upper limit " +
                               fmt(j.upper));
      }
    } else if (j.type == JointType::Revolute || j.type == JointType::Prismatic) {
      throw Error(ctx, std::string(joint_type_name(j.type)) + " joint '" + j.name + "' has no <limit>");
    }
    if (uj.mimic) {
      j.mimic_joint = uj.mimic->joint_name;
      j.mimic_multiplier = uj.mimic->multiplier;
      j.mimic_offset = uj.mimic->offset;
    }
    return j;
  };

  std::vector<urdf::LinkConstSharedPtr> stack{model->getRoot()};
  while (!stack.empty()) {
    urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();

    if (link->parent_joint) out.joints_.push_back(convert_joint(*link->parent_joint));
    LinkInfo li;
    li.name = link->name;
    if (link->parent_joint) li.parent_joint = link->parent_joint->name;
    if (link->inertial) li.mass = link->inertial->mass;
    li.has_visual = static_cast<bool>(link->visual) || !link->visual_array.empty();
    li.has_collision = static_cast<bool>(link->collision) || !link->collision_array.empty();
    out.links_.push_back(std::move(li));

    std::vector<urdf::JointSharedPtr> children = link->child_joints;
    std::sort(children.begin(), children.end(),
              [](const urdf::JointSharedPtr& a, const urdf::JointSharedPtr& b) { return a->name < b->name; });
    // Push in reverse so the first child (by joint name) is visited first.
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      urdf::LinkConstSharedPtr child = model->getLink((*it)->child_link_name);
      if (!child) throw Error(ctx, "joint '" + (*it)->name + "' names a missing child link");
      stack.push_back(child);
    }
  }

  // Links the walk from the root did not reach sit on a joint cycle (or below one): urdfdom gives
  // such a link a parent, so it is no second root, but no chain leads to it from the root.
  if (out.links_.size() != model->links_.size()) {
    std::vector<std::string> cut_off;
    for (const auto& entry : model->links_) {
      const std::string& name = entry.first;
      if (std::none_of(out.links_.begin(), out.links_.end(), [&](const LinkInfo& l) { return l.name == name; }))
        cut_off.push_back(name);
    }
    throw Error(ctx, "link '" + cut_off.front() + "' is not connected to the root link '" + out.root_link_ +
                         "': its parent joints form a cycle (unreachable links: " + join_names(cut_off) + ")");
  }

  for (const auto& j : out.joints_) {
    if (j.mimic_joint.empty()) continue;
    const bool found = std::any_of(out.joints_.begin(), out.joints_.end(),
                                   [&](const JointInfo& o) { return o.name == j.mimic_joint; });
    if (!found) throw Error(ctx, "joint '" + j.name + "' mimics unknown joint '" + j.mimic_joint + "'");
  }
  return out;
}

const JointInfo& RobotModel::joint(const std::string& name) const {
  for (const auto& j : joints_)
    if (j.name == name) return j;
  std::vector<std::string> names;
  for (const auto& j : joints_) names.push_back(j.name);
  throw Error("robot '" + name_ + "' (" + source_ + ")",
              "no joint named '" + name + "'; joints: " + join_names(names));
}

bool RobotModel::has_link(const std::string& name) const {
  return std::any_of(links_.begin(), links_.end(), [&](const LinkInfo& l) { return l.name == name; });
}

std::vector<std::string> RobotModel::leaf_links() const {
  std::vector<std::string> out;
  for (const auto& l : links_) {
    const bool has_child = std::any_of(joints_.begin(), joints_.end(),
                                       [&](const JointInfo& j) { return j.parent_link == l.name; });
    if (!has_child) out.push_back(l.name);
  }
  return out;
}

KinematicChain RobotModel::chain(const std::string& tip, const std::string& root_in) const {
  const std::string root = root_in.empty() ? root_link_ : root_in;
  const std::string ctx = "robot '" + name_ + "' (" + source_ + ")";
  std::vector<std::string> link_names;
  for (const auto& l : links_) link_names.push_back(l.name);
  for (const std::string* n : {&tip, &root}) {
    if (!has_link(*n))
      throw Error(ctx, "no link named '" + *n + "' for the chain '" + root + "' -> '" + tip +
                           "'; links: " + join_names(link_names));
  }

  std::map<std::string, const JointInfo*> parent_joint_of;
  for (const auto& j : joints_) parent_joint_of[j.child_link] = &j;

  // Walk up from the tip until the root; the path is collected tip-first.
  std::vector<const JointInfo*> path;
  std::vector<std::string> visited{tip};
  std::string link = tip;
  while (link != root) {
    auto it = parent_joint_of.find(link);
    if (it == parent_joint_of.end()) {
      std::string up;
      for (size_t i = 0; i < visited.size(); ++i) up += (i ? " -> " : "") + visited[i];
      throw Error(ctx, "link '" + tip + "' is not below link '" + root + "' (going up from the tip: " + up +
                           "); links: " + join_names(link_names));
    }
    path.push_back(it->second);
    link = it->second->parent_link;
    visited.push_back(link);
  }
  std::reverse(path.begin(), path.end());

  KinematicChain c;
  c.root_ = root;
  c.tip_ = tip;
  Eigen::Isometry3d acc = Eigen::Isometry3d::Identity();
  for (const JointInfo* j : path) {
    if (j->type == JointType::Fixed) {
      acc = acc * j->origin;
    } else if (is_movable(j->type)) {
      c.segments_.push_back(acc * j->origin);
      c.joints_.push_back(*j);
      acc = Eigen::Isometry3d::Identity();
    } else {
      throw Error(ctx, std::string(joint_type_name(j->type)) + " joint '" + j->name + "' on the chain '" +
                           root + "' -> '" + tip + "' is not supported");
    }
  }
  c.segments_.push_back(acc);
  return c;
}

// ------------------------------------------------------------------------------------------------
// KinematicChain

std::vector<std::string> KinematicChain::joint_names() const {
  std::vector<std::string> out;
  out.reserve(joints_.size());
  for (const auto& j : joints_) out.push_back(j.name);
  return out;
}

Eigen::VectorXd KinematicChain::lower() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[i].has_limits ? joints_[i].lower : -kInf;
  return v;
}

Eigen::VectorXd KinematicChain::upper() const {
  Eigen::VectorXd v(dof());
  for (int i = 0; i < dof(); ++i) v[i] = joints_[i].has_limits ? joints_[i].upper : kInf;
  return v;
}

Eigen::VectorXd KinematicChain::mid_range() const {
  Eigen::VectorXd v = Eigen::VectorXd::Zero(dof());
  for (int i = 0; i < dof(); ++i)
    if (joints_[i].has_limits) v[i] = 0.5 * (joints_[i].lower + joints_[i].upper);
  return v;
}

void KinematicChain::check_q(const Eigen::VectorXd& q, const char* what) const {
  const std::string ctx = "chain '" + root_ + "' -> '" + tip_ + "'";
  if (q.size() != dof())
    throw Error(ctx, std::string(what) + " has " + std::to_string(q.size()) + " values, expected " +
                         std::to_string(dof()) + " (joints: " + join_names(joint_names()) + ")");
  for (int i = 0; i < q.size(); ++i)
    if (!std::isfinite(q[i]))
      throw Error(ctx, std::string(what) + "[" + std::to_string(i) + "] (joint '" + joints_[i].name +
                           "') is not finite: " + fmt(q[i]));
}

Eigen::Isometry3d KinematicChain::evaluate(const Eigen::VectorXd& q, Eigen::MatrixXd* J) const {
  const int n = dof();
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  // Axis (world) and origin (world) of every joint, gathered on the way for the Jacobian.
  Eigen::Matrix<double, 3, Eigen::Dynamic> axes(3, n), origins(3, n);
  for (int i = 0; i < n; ++i) {
    T = T * segments_[i];
    axes.col(i) = T.linear() * joints_[i].axis;
    origins.col(i) = T.translation();
    T = T * joint_motion(joints_[i], q[i]);
  }
  T = T * segments_[n];
  if (J) {
    J->resize(6, n);
    const Eigen::Vector3d p = T.translation();
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d z = axes.col(i);
      if (joints_[i].type == JointType::Prismatic) {
        J->block<3, 1>(0, i) = z;
        J->block<3, 1>(3, i).setZero();
      } else {
        J->block<3, 1>(0, i) = z.cross(p - origins.col(i));
        J->block<3, 1>(3, i) = z;
      }
    }
  }
  return T;
}

Eigen::Isometry3d KinematicChain::forward(const Eigen::VectorXd& q) const {
  check_q(q, "q");
  return evaluate(q, nullptr);
}

Eigen::MatrixXd KinematicChain::jacobian(const Eigen::VectorXd& q) const {
  check_q(q, "q");
  Eigen::MatrixXd J;
  evaluate(q, &J);
  return J;
}

Eigen::VectorXd KinematicChain::clamp(const Eigen::VectorXd& q) const {
  check_q(q, "q");
  Eigen::VectorXd out = q;
  for (int i = 0; i < dof(); ++i)
    if (joints_[i].has_limits) out[i] = std::min(std::max(out[i], joints_[i].lower), joints_[i].upper);
  return out;
}

bool KinematicChain::within_limits(const Eigen::VectorXd& q, double tolerance) const {
  check_q(q, "q");
  for (int i = 0; i < dof(); ++i) {
    if (!joints_[i].has_limits) continue;
    if (q[i] < joints_[i].lower - tolerance || q[i] > joints_[i].upper + tolerance) return false;
  }
  return true;
}

double KinematicChain::reach() const {
  // Every fixed offset contributes at most its length, rotations contribute nothing, and a
  // prismatic joint at most its largest excursion.
  double r = 0.0;
  for (const auto& s : segments_) r += s.translation().norm();
  for (const auto& j : joints_) {
    if (j.type != JointType::Prismatic) continue;
    r += j.has_limits ? std::max(std::abs(j.lower), std::abs(j.upper)) : kInf;
  }
  return r;
}

IkResult KinematicChain::inverse(const Eigen::Isometry3d& target, const Eigen::VectorXd& seed,
                                 const IkOptions& opt) const {
  const std::string ctx = "IK for chain '" + root_ + "' -> '" + tip_ + "'";
  if (!target.matrix().allFinite()) throw Error(ctx, "the target pose is not finite");
  {
    const Eigen::Matrix3d R = target.linear();
    const double ortho = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
    if (ortho > 1e-6 || R.determinant() < 0)
      throw Error(ctx, "the target rotation is not a proper rotation (|R^T R - I| = " + fmt(ortho) + ")");
  }
  if (opt.max_iterations < 1 || !(opt.damping >= 0) || !(opt.position_tolerance > 0) ||
      !(opt.rotation_tolerance > 0) || !(opt.rotation_weight >= 0) || !(opt.max_step > 0) || opt.restarts < 0)
    throw Error(ctx, "invalid IkOptions (need max_iterations >= 1, damping >= 0, tolerances > 0, "
                     "rotation_weight >= 0, max_step > 0, restarts >= 0)");

  if (seed.size() != 0) check_q(seed, "IK seed");
  Eigen::VectorXd q0 = seed.size() == 0 ? mid_range() : seed;
  if (opt.respect_limits) q0 = clamp(q0);

  const int n = dof();
  const double w = opt.rotation_weight;
  const bool check_rotation = w > 0;

  IkResult best;
  best.q = q0;

  // Early rejection: no configuration can place the tip farther from the root than reach().
  const double distance = target.translation().norm();
  const double reach_bound = reach();
  if (distance > reach_bound + opt.position_tolerance) {
    const Eigen::Isometry3d T = evaluate(q0, nullptr);
    best.position_error = (target.translation() - T.translation()).norm();
    best.rotation_error = rotation_log(target.linear() * T.linear().transpose()).norm();
    best.message = "target is " + fmt(distance) + " m from the chain root '" + root_ +
                   "', beyond the reach of " + fmt(reach_bound) + " m; not attempted";
    return best;
  }

  // The 6D error [p_t - p; w * log(R_t R^T)], both in the root frame like the Jacobian.
  auto error_of = [&](const Eigen::Isometry3d& T) {
    Vector6d e;
    e.head<3>() = target.translation() - T.translation();
    e.tail<3>() = w * rotation_log(target.linear() * T.linear().transpose());
    return e;
  };
  auto converged_at = [&](const Vector6d& e) {
    return e.head<3>().norm() < opt.position_tolerance &&
           (!check_rotation || e.tail<3>().norm() < w * opt.rotation_tolerance);
  };

  std::mt19937_64 rng(opt.seed);
  auto random_q = [&]() {
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) {
      const JointInfo& j = joints_[i];
      double lo, hi;
      if (j.has_limits) {
        lo = j.lower, hi = j.upper;
      } else if (j.type == JointType::Prismatic) {
        lo = -1.0, hi = 1.0;
      } else {
        lo = -kPi, hi = kPi;
      }
      q[i] = lo + (hi - lo) * uniform01(rng);
    }
    return q;
  };

  if (n == 0) {  // nothing to move: report how far the fixed tip is
    const Vector6d e = error_of(evaluate(q0, nullptr));
    best.converged = converged_at(e);
    best.position_error = e.head<3>().norm();
    best.rotation_error = rotation_log(target.linear() * evaluate(q0, nullptr).linear().transpose()).norm();
    best.attempts = 1;
    if (!best.converged) best.message = "the chain has no movable joints and its tip is not at the target";
    return best;
  }

  double best_cost = kInf;
  int total_iterations = 0;
  const double lambda2 = opt.damping * opt.damping;
  Eigen::MatrixXd J(6, n), Jn(6, n);

  for (int attempt = 0; attempt <= opt.restarts; ++attempt) {
    Eigen::VectorXd q = attempt == 0 ? q0 : random_q();
    Eigen::Isometry3d T = evaluate(q, &J);
    Vector6d e = error_of(T);
    double cost = e.norm();
    bool converged = converged_at(e);
    int it = 0;
    while (!converged && it < opt.max_iterations) {
      ++it;
      // Damped least squares: dq = J^T (J J^T + lambda_eff^2 I)^-1 e, orientation rows weighted by w.
      Eigen::MatrixXd Jw = J;
      Jw.bottomRows<3>() *= w;
      Eigen::Matrix<double, 6, 6> A = Jw * Jw.transpose();
      // Error-adaptive damping (Sugihara 2011): heavy far from the target, where a linear step is a
      // poor guide, down to lambda^2 near it so the last steps are close to Gauss-Newton.
      A.diagonal().array() += lambda2 + 0.5 * cost * cost;
      Eigen::VectorXd dq = Jw.transpose() * A.ldlt().solve(e);
      const double largest = dq.cwiseAbs().maxCoeff();
      if (largest > opt.max_step) dq *= opt.max_step / largest;

      // Backtracking: accept the first fraction of the step that lowers the error. With none, the
      // iterate sits in a local minimum (or is pinned by a limit): give up on this start.
      bool accepted = false;
      double alpha = 1.0;
      for (int k = 0; k < 6 && !accepted; ++k, alpha *= 0.5) {
        Eigen::VectorXd qn = q + alpha * dq;
        if (opt.respect_limits) {
          for (int i = 0; i < n; ++i)
            if (joints_[i].has_limits) qn[i] = std::min(std::max(qn[i], joints_[i].lower), joints_[i].upper);
        }
        const Eigen::Isometry3d Tn = evaluate(qn, &Jn);
        const Vector6d en = error_of(Tn);
        const double cn = en.norm();
        if (cn < cost) {
          q = qn, T = Tn, e = en, cost = cn;
          J.swap(Jn);
          accepted = true;
        }
      }
      converged = converged_at(e);
      if (!accepted) break;
    }
    total_iterations += it;

    // Keep the best attempt: a converged one always wins, otherwise the lowest weighted error.
    if (converged || cost < best_cost) {
      best_cost = cost;
      best.q = q;
      best.position_error = e.head<3>().norm();
      best.rotation_error = rotation_log(target.linear() * T.linear().transpose()).norm();
      best.converged = converged;
    }
    best.attempts = attempt + 1;
    if (converged) break;
  }
  best.iterations = total_iterations;
  if (!best.converged) {
    best.message = "did not converge in " + std::to_string(best.attempts) + " attempt(s), " +
                   std::to_string(total_iterations) + " iterations: best position error " +
                   fmt(best.position_error) + " m (tolerance " + fmt(opt.position_tolerance) + ")";
    if (check_rotation)
      best.message += ", rotation error " + fmt(best.rotation_error) + " rad (tolerance " +
                      fmt(opt.rotation_tolerance) + ")";
    best.message += "; the target may be outside the workspace or blocked by joint limits";
  }
  return best;
}

}  // namespace vtla
