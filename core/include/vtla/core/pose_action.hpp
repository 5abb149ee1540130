#pragma once
// Relative tool-pose actions, shared by the arm end-effectors (parallel gripper, dexterous hand).
// Eigen only, no LibTorch: the control loop and the data recorder use it too.
//
// A pose action is 9 numbers [dx, dy, dz, r6d_0..r6d_5] (OmniVTLA paper §3: "3 relative positions,
// 6 relative angles"; 6D rotation of Zhou et al., see rotation6d.hpp). Both parts are expressed in
// the arm's root frame, about the tool centre point:
//
//     p_target = p_ref + dp                      (dp in the root frame)
//     R_target = R_rel * R_ref                   (R_rel a rotation of the root frame's axes,
//                                                 applied about the TCP, not about the root origin)
//
// Why the left product (root frame) rather than R_ref * R_rel (tool frame): the translation is a
// root-frame vector, and the rotation should be read in the same frame so that one action means one
// motion of the tool whatever its current orientation — a teleoperator's (SpaceMouse/VR) delta,
// which is where demonstration actions come from, is a base-frame delta. It also makes the
// action-space statistics independent of how the tool happened to be oriented when recorded, and
// the identity rotation [1 0 0 0 1 0] is "no motion" in both conventions.
//
// Chunks: `chunk_start` makes every step of an H-step chunk relative to the pose at the time the
// chunk was predicted (openpi's delta actions); `previous` makes step k relative to the decoded
// (already clamped) pose of step k-1, the first step relative to the chunk start.
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "vtla/core/export.hpp"

namespace vtla {

using PoseAction = Eigen::Matrix<double, 9, 1>;
constexpr int kPoseActionDim = 9;

// "dx", "dy", "dz", "r6d_0" ... "r6d_5".
VTLA_CORE_API const std::vector<std::string>& pose_action_names();
// "x", "y", "z", "r6d_0" ... "r6d_5": the absolute pose as a state vector.
VTLA_CORE_API const std::vector<std::string>& pose_state_names();

enum class RelativeTo { ChunkStart, Previous };
// "chunk_start" | "previous"; anything else is an Error naming `context` and the allowed values.
VTLA_CORE_API RelativeTo parse_relative_to(const std::string& text, const std::string& context = "relative_to");
VTLA_CORE_API const char* relative_to_name(RelativeTo mode);

// Axis-aligned box in the root frame that every commanded tool position is clamped into.
struct VTLA_CORE_API Workspace {
  Eigen::Vector3d min = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  Eigen::Vector3d max = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());

  // From two 3-vectors (e.g. config float_lists); wrong sizes, NaN or min > max are an Error naming `context`.
  static Workspace from_bounds(const std::vector<double>& lo, const std::vector<double>& hi,
                               const std::string& context = "workspace");
  bool contains(const Eigen::Vector3d& p) const;
  Eigen::Vector3d clamp(const Eigen::Vector3d& p) const;
  Eigen::Vector3d extent() const { return max - min; }
};

// Absolute pose from one action applied to `reference` (the formula above). The 6D part is
// re-orthonormalised (Gram-Schmidt); a degenerate one is an Error.
VTLA_CORE_API Eigen::Isometry3d apply_pose_action(const Eigen::Isometry3d& reference, const PoseAction& action);
// The action that apply_pose_action turns `reference` into `target` (exact inverse for rotations).
VTLA_CORE_API PoseAction pose_action_between(const Eigen::Isometry3d& reference, const Eigen::Isometry3d& target);

// Absolute pose <-> [x, y, z, r6d_0..r6d_5] (the EEF part of a VTLA state vector).
VTLA_CORE_API PoseAction pose_to_vector(const Eigen::Isometry3d& pose);
VTLA_CORE_API Eigen::Isometry3d pose_from_vector(const PoseAction& v);

struct VTLA_CORE_API DecodedPose {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  bool clamped = false;  // the workspace moved the position
};

// Rejects a chunk whose width is not names.size() (Error "<context>: action chunk has shape [H, C];
// expected [H, N] (names...)") or that holds NaN/Inf (Error naming the step, the dimension name and
// its column).
VTLA_CORE_API void check_action_chunk(const Eigen::MatrixXd& actions, const std::vector<std::string>& names,
                                      const std::string& context);

// Decodes columns [first_col, first_col + 9) of each row of `actions` into absolute, workspace-
// clamped poses, starting from `start` (the tool pose when the chunk was predicted). Errors from a
// degenerate 6D part name the step.
VTLA_CORE_API std::vector<DecodedPose> decode_pose_chunk(const Eigen::MatrixXd& actions, const Eigen::Isometry3d& start,
                                                         RelativeTo mode, const Workspace& workspace, int first_col = 0);
// Inverse of decode_pose_chunk for poses inside the workspace: H x 9 actions.
VTLA_CORE_API Eigen::MatrixXd encode_pose_chunk(const std::vector<Eigen::Isometry3d>& poses, const Eigen::Isometry3d& start,
                                                RelativeTo mode);

}  // namespace vtla
