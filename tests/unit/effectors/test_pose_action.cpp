// The shared relative-pose action math (core/pose_action): the rotation convention, the two chunk
// modes, workspace clamping, and the NaN/Inf/shape checks. No plugins involved.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "error_of.hpp"

#include "vtla/core/error.hpp"
#include "vtla/core/pose_action.hpp"
#include "vtla/core/rotation6d.hpp"

namespace {

using vtla::PoseAction;
using vtla::RelativeTo;

using vtla::test::error_of;

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

Eigen::Isometry3d random_pose(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = random_rotation(rng);
  T.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng) + 0.5);
  return T;
}

Eigen::Matrix3d rot(double angle, const Eigen::Vector3d& axis) { return Eigen::AngleAxisd(angle, axis).toRotationMatrix(); }

PoseAction action(const Eigen::Vector3d& dp, const Eigen::Matrix3d& R_rel) {
  PoseAction a;
  a << dp, vtla::rotation_to_6d(R_rel);
  return a;
}

double rotation_distance(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

TEST(PoseAction, NamesAreThePapersLayout) {
  const auto& n = vtla::pose_action_names();
  ASSERT_EQ(n.size(), 9u);
  EXPECT_EQ(n[0], "dx");
  EXPECT_EQ(n[2], "dz");
  EXPECT_EQ(n[3], "r6d_0");
  EXPECT_EQ(n[8], "r6d_5");
  EXPECT_EQ(vtla::pose_state_names()[0], "x");
}

TEST(PoseAction, RotationIsAppliedInTheRootFrameOnTheLeft) {
  // R_target = R_rel * R_ref. With R_ref = Rx(90) and R_rel = Rz(90) the tool's z axis (which Rx
  // turned to -y) is turned by Rz about the root z to +x; the tool-frame convention would differ.
  Eigen::Isometry3d ref = Eigen::Isometry3d::Identity();
  ref.linear() = rot(M_PI / 2, Eigen::Vector3d::UnitX());
  ref.translation() = Eigen::Vector3d(0.3, -0.2, 0.5);
  const Eigen::Matrix3d R_rel = rot(M_PI / 2, Eigen::Vector3d::UnitZ());
  const Eigen::Isometry3d out = vtla::apply_pose_action(ref, action(Eigen::Vector3d(0.01, 0.02, -0.03), R_rel));
  EXPECT_LT((out.linear() - R_rel * ref.linear()).norm(), 1e-12);
  EXPECT_GT((out.linear() - ref.linear() * R_rel).norm(), 0.5);  // not the tool-frame product
  EXPECT_LT((out.linear().col(2) - Eigen::Vector3d::UnitX()).norm(), 1e-12);
  // The translation is a root-frame vector added at the TCP, untouched by the rotation.
  EXPECT_LT((out.translation() - Eigen::Vector3d(0.31, -0.18, 0.47)).norm(), 1e-12);
}

TEST(PoseAction, IdentityActionIsNoMotion) {
  std::mt19937 rng(1);
  const Eigen::Isometry3d ref = random_pose(rng);
  PoseAction a;
  a << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  EXPECT_LT((vtla::apply_pose_action(ref, a).matrix() - ref.matrix()).norm(), 1e-12);
}

TEST(PoseAction, BetweenInvertsApplyForRandomPoses) {
  std::mt19937 rng(7);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Isometry3d ref = random_pose(rng), target = random_pose(rng);
    const PoseAction a = vtla::pose_action_between(ref, target);
    const Eigen::Isometry3d back = vtla::apply_pose_action(ref, a);
    ASSERT_LT((back.matrix() - target.matrix()).norm(), 1e-12) << "pose " << i;
    // ... and the other way round, from a canonical action.
    const PoseAction b = action(Eigen::Vector3d(0.1, -0.05, 0.2), random_rotation(rng));
    ASSERT_LT((vtla::pose_action_between(ref, vtla::apply_pose_action(ref, b)) - b).norm(), 1e-12) << "action " << i;
  }
}

TEST(PoseAction, PoseVectorRoundTrip) {
  std::mt19937 rng(3);
  const Eigen::Isometry3d T = random_pose(rng);
  const PoseAction v = vtla::pose_to_vector(T);
  EXPECT_LT((v.head<3>() - T.translation()).norm(), 1e-15);
  EXPECT_LT((v.segment<3>(3) - T.linear().col(0)).norm(), 1e-15);  // 6D = first two columns
  EXPECT_LT((v.segment<3>(6) - T.linear().col(1)).norm(), 1e-15);
  EXPECT_LT((vtla::pose_from_vector(v).matrix() - T.matrix()).norm(), 1e-12);
}

TEST(PoseAction, ChunkStartMakesEveryStepRelativeToTheStart) {
  const Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  Eigen::MatrixXd chunk(3, 9);
  for (int k = 0; k < 3; ++k) chunk.row(k) = action(Eigen::Vector3d(0.1, 0, 0), rot(M_PI / 6, Eigen::Vector3d::UnitZ())).transpose();
  const auto poses = vtla::decode_pose_chunk(chunk, start, RelativeTo::ChunkStart, vtla::Workspace{});
  ASSERT_EQ(poses.size(), 3u);
  for (const auto& p : poses) {
    EXPECT_NEAR(p.pose.translation().x(), 0.1, 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(p.pose.linear()).angle(), M_PI / 6, 1e-12);
    EXPECT_FALSE(p.clamped);
  }
}

TEST(PoseAction, PreviousIntegratesStepByStep) {
  const Eigen::Isometry3d start = Eigen::Isometry3d::Identity();
  Eigen::MatrixXd chunk(3, 9);
  for (int k = 0; k < 3; ++k) chunk.row(k) = action(Eigen::Vector3d(0.1, 0, 0), rot(M_PI / 6, Eigen::Vector3d::UnitZ())).transpose();
  const auto poses = vtla::decode_pose_chunk(chunk, start, RelativeTo::Previous, vtla::Workspace{});
  ASSERT_EQ(poses.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(poses[k].pose.translation().x(), 0.1 * (k + 1), 1e-12);
    EXPECT_NEAR(rotation_distance(poses[k].pose.linear(), rot(M_PI / 6 * (k + 1), Eigen::Vector3d::UnitZ())), 0.0, 1e-9);
  }
}

TEST(PoseAction, EncodeChunkInvertsDecodeInBothModes) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  const Eigen::Isometry3d start = random_pose(rng);
  Eigen::MatrixXd chunk(8, 9);
  for (int k = 0; k < 8; ++k)
    chunk.row(k) = action(Eigen::Vector3d(u(rng), u(rng), u(rng)), random_rotation(rng)).transpose();
  for (RelativeTo mode : {RelativeTo::ChunkStart, RelativeTo::Previous}) {
    const auto decoded = vtla::decode_pose_chunk(chunk, start, mode, vtla::Workspace{});
    std::vector<Eigen::Isometry3d> poses;
    for (const auto& d : decoded) poses.push_back(d.pose);
    const Eigen::MatrixXd back = vtla::encode_pose_chunk(poses, start, mode);
    EXPECT_LT((back - chunk).cwiseAbs().maxCoeff(), 1e-9) << vtla::relative_to_name(mode);
  }
}

TEST(PoseAction, WorkspaceClampsAndPreviousContinuesFromTheClampedPose) {
  const vtla::Workspace ws = vtla::Workspace::from_bounds({-1, -1, -1}, {0.15, 1, 1});
  Eigen::MatrixXd chunk(3, 9);
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  chunk.row(0) = action(Eigen::Vector3d(0.1, 0, 0), I).transpose();
  chunk.row(1) = action(Eigen::Vector3d(0.1, 0, 0), I).transpose();
  chunk.row(2) = action(Eigen::Vector3d(-0.1, 0, 0), I).transpose();
  const Eigen::Isometry3d start = Eigen::Isometry3d::Identity();

  const auto prev = vtla::decode_pose_chunk(chunk, start, RelativeTo::Previous, ws);
  EXPECT_NEAR(prev[0].pose.translation().x(), 0.1, 1e-12);
  EXPECT_FALSE(prev[0].clamped);
  EXPECT_NEAR(prev[1].pose.translation().x(), 0.15, 1e-12);  // 0.2 clamped to the box
  EXPECT_TRUE(prev[1].clamped);
  EXPECT_NEAR(prev[2].pose.translation().x(), 0.05, 1e-12);  // from the commanded 0.15, not 0.2
  EXPECT_FALSE(prev[2].clamped);

  chunk.row(1) = action(Eigen::Vector3d(0.3, 0, -2.5), I).transpose();
  const auto cs = vtla::decode_pose_chunk(chunk, start, RelativeTo::ChunkStart, ws);
  EXPECT_NEAR(cs[1].pose.translation().x(), 0.15, 1e-12);
  EXPECT_NEAR(cs[1].pose.translation().z(), -1.0, 1e-12);
  EXPECT_TRUE(cs[1].clamped);
  EXPECT_NEAR(cs[2].pose.translation().x(), -0.1, 1e-12);
  EXPECT_TRUE(ws.contains(Eigen::Vector3d(0.15, 1, -1)));
  EXPECT_FALSE(ws.contains(Eigen::Vector3d(0.151, 0, 0)));
}

TEST(PoseAction, WorkspaceBoundsAreValidated) {
  EXPECT_NE(error_of([] { vtla::Workspace::from_bounds({0, 0}, {1, 1, 1}, "cfg.yaml:3:1: workspace_min"); }).find("cfg.yaml:3:1"),
            std::string::npos);
  const std::string msg = error_of([] { vtla::Workspace::from_bounds({0, 0.5, 0}, {1, 0.2, 1}); });
  EXPECT_NE(msg.find("min y = 0.5 is above max y = 0.2"), std::string::npos) << msg;
  EXPECT_NE(error_of([] { vtla::Workspace::from_bounds({0, std::nan(""), 0}, {1, 1, 1}); }).find("NaN"), std::string::npos);
}

TEST(PoseAction, NanAndInfNameStepAndDimension) {
  const std::vector<std::string> names = {"dx", "dy", "dz", "r6d_0", "r6d_1", "r6d_2", "r6d_3", "r6d_4", "r6d_5", "gripper"};
  Eigen::MatrixXd chunk = Eigen::MatrixXd::Zero(4, 10);
  vtla::check_action_chunk(chunk, names, "ctx");  // all finite: fine
  chunk(2, 1) = std::numeric_limits<double>::quiet_NaN();
  std::string msg = error_of([&] { vtla::check_action_chunk(chunk, names, "ctx"); });
  EXPECT_NE(msg.find("step 2"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'dy'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;
  chunk(2, 1) = 0;
  chunk(3, 9) = -std::numeric_limits<double>::infinity();
  msg = error_of([&] { vtla::check_action_chunk(chunk, names, "ctx"); });
  EXPECT_NE(msg.find("step 3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'gripper'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("-Inf"), std::string::npos) << msg;
}

TEST(PoseAction, WrongWidthNamesTheShape) {
  const std::string msg = error_of([] { vtla::check_action_chunk(Eigen::MatrixXd::Zero(5, 7), vtla::pose_action_names(), "ctx"); });
  EXPECT_NE(msg.find("[5, 7]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("[H, 9]"), std::string::npos) << msg;
}

TEST(PoseAction, DegenerateRotationNamesTheStep) {
  Eigen::MatrixXd chunk = Eigen::MatrixXd::Zero(3, 9);
  chunk.row(0) << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  chunk.row(1) << 0, 0, 0, 1, 0, 0, 0, 1, 0;
  // Row 2: both 6D columns zero.
  const std::string msg = error_of([&] {
    vtla::decode_pose_chunk(chunk, Eigen::Isometry3d::Identity(), RelativeTo::ChunkStart, vtla::Workspace{});
  });
  EXPECT_NE(msg.find("step 2"), std::string::npos) << msg;
}

TEST(PoseAction, RelativeToParsesAndRejects) {
  EXPECT_EQ(vtla::parse_relative_to("chunk_start"), RelativeTo::ChunkStart);
  EXPECT_EQ(vtla::parse_relative_to("previous"), RelativeTo::Previous);
  EXPECT_NE(error_of([] { vtla::parse_relative_to("absolute", "x.yaml:2:14"); }).find("x.yaml:2:14"), std::string::npos);
}

}  // namespace
