#include "vtla/core/pose_action.hpp"

#include <cmath>
#include <sstream>

#include "vtla/core/error.hpp"
#include "vtla/core/rotation6d.hpp"

namespace vtla {

const std::vector<std::string>& pose_action_names() {
  static const std::vector<std::string> names = {"dx", "dy", "dz", "r6d_0", "r6d_1", "r6d_2", "r6d_3", "r6d_4", "r6d_5"};
  return names;
}

const std::vector<std::string>& pose_state_names() {
  static const std::vector<std::string> names = {"x", "y", "z", "r6d_0", "r6d_1", "r6d_2", "r6d_3", "r6d_4", "r6d_5"};
  return names;
}

RelativeTo parse_relative_to(const std::string& text, const std::string& context) {
  if (text == "chunk_start") return RelativeTo::ChunkStart;
  if (text == "previous") return RelativeTo::Previous;
  throw Error(context, "unknown relative_to mode '" + text + "' (expected chunk_start or previous)");
}

const char* relative_to_name(RelativeTo mode) {
  return mode == RelativeTo::ChunkStart ? "chunk_start" : "previous";
}

Workspace Workspace::from_bounds(const std::vector<double>& lo, const std::vector<double>& hi, const std::string& context) {
  if (lo.size() != 3 || hi.size() != 3)
    throw Error(context, "workspace bounds need 3 values each (x, y, z in the root frame), got " +
                             std::to_string(lo.size()) + " and " + std::to_string(hi.size()));
  static const char* axes[] = {"x", "y", "z"};
  Workspace w;
  for (int i = 0; i < 3; ++i) {
    if (std::isnan(lo[i]) || std::isnan(hi[i])) throw Error(context, std::string("workspace bound on ") + axes[i] + " is NaN");
    if (lo[i] > hi[i]) {
      std::ostringstream os;
      os << "workspace min " << axes[i] << " = " << lo[i] << " is above max " << axes[i] << " = " << hi[i];
      throw Error(context, os.str());
    }
    w.min[i] = lo[i];
    w.max[i] = hi[i];
  }
  return w;
}

bool Workspace::contains(const Eigen::Vector3d& p) const {
  return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
}

Eigen::Vector3d Workspace::clamp(const Eigen::Vector3d& p) const { return p.cwiseMax(min).cwiseMin(max); }

Eigen::Isometry3d apply_pose_action(const Eigen::Isometry3d& reference, const PoseAction& action) {
  const Vector6d r6 = action.tail<6>();
  const Eigen::Matrix3d R_rel = rotation_from_6d(r6);
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = R_rel * reference.linear();  // root-frame rotation about the TCP (see header)
  out.translation() = reference.translation() + action.head<3>();
  return out;
}

PoseAction pose_action_between(const Eigen::Isometry3d& reference, const Eigen::Isometry3d& target) {
  PoseAction a;
  a.head<3>() = target.translation() - reference.translation();
  // R_target = R_rel R_ref  =>  R_rel = R_target R_ref^T (rotation matrices: inverse = transpose).
  a.tail<6>() = rotation_to_6d(target.linear() * reference.linear().transpose());
  return a;
}

PoseAction pose_to_vector(const Eigen::Isometry3d& pose) {
  PoseAction v;
  v.head<3>() = pose.translation();
  v.tail<6>() = rotation_to_6d(pose.linear());
  return v;
}

Eigen::Isometry3d pose_from_vector(const PoseAction& v) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = rotation_from_6d(v.tail<6>());
  pose.translation() = v.head<3>();
  return pose;
}

void check_action_chunk(const Eigen::MatrixXd& actions, const std::vector<std::string>& names, const std::string& context) {
  const auto n = static_cast<Eigen::Index>(names.size());
  if (actions.cols() != n) {
    std::string list;
    for (const auto& s : names) list += (list.empty() ? "" : ", ") + s;
    throw Error(context, "action chunk has shape " + shape_string({actions.rows(), actions.cols()}) + "; expected [H, " +
                             std::to_string(n) + "] (" + list + ")");
  }
  for (Eigen::Index k = 0; k < actions.rows(); ++k)
    for (Eigen::Index d = 0; d < n; ++d) {
      const double v = actions(k, d);
      if (std::isfinite(v)) continue;
      throw Error(context, "action step " + std::to_string(k) + ", dimension '" + names[d] + "' (column " +
                               std::to_string(d) + ") is " + (std::isnan(v) ? "NaN" : (v > 0 ? "+Inf" : "-Inf")));
    }
}

std::vector<DecodedPose> decode_pose_chunk(const Eigen::MatrixXd& actions, const Eigen::Isometry3d& start, RelativeTo mode,
                                           const Workspace& workspace, int first_col) {
  if (first_col < 0 || actions.cols() < first_col + kPoseActionDim)
    throw Error("decode_pose_chunk", "action chunk has shape " + shape_string({actions.rows(), actions.cols()}) +
                                         "; the pose part needs columns " + std::to_string(first_col) + ".." +
                                         std::to_string(first_col + kPoseActionDim - 1));
  std::vector<DecodedPose> out;
  out.reserve(static_cast<size_t>(actions.rows()));
  Eigen::Isometry3d reference = start;
  for (Eigen::Index k = 0; k < actions.rows(); ++k) {
    const PoseAction a = actions.row(k).segment<kPoseActionDim>(first_col).transpose();
    DecodedPose d;
    try {
      d.pose = apply_pose_action(reference, a);
    } catch (const Error& e) {
      throw e.with_context("action step " + std::to_string(k) + " (r6d_0..r6d_5)");
    }
    const Eigen::Vector3d p = d.pose.translation();
    const Eigen::Vector3d c = workspace.clamp(p);
    d.clamped = (c != p);
    d.pose.translation() = c;
    // `previous`: the next step starts where this one was actually commanded (after clamping).
    if (mode == RelativeTo::Previous) reference = d.pose;
    out.push_back(d);
  }
  return out;
}

Eigen::MatrixXd encode_pose_chunk(const std::vector<Eigen::Isometry3d>& poses, const Eigen::Isometry3d& start, RelativeTo mode) {
  Eigen::MatrixXd out(static_cast<Eigen::Index>(poses.size()), kPoseActionDim);
  Eigen::Isometry3d reference = start;
  for (size_t k = 0; k < poses.size(); ++k) {
    out.row(static_cast<Eigen::Index>(k)) = pose_action_between(reference, poses[k]).transpose();
    if (mode == RelativeTo::Previous) reference = poses[k];
  }
  return out;
}

}  // namespace vtla
