// end_effector.parallel_gripper and end_effector.dexterous_hand, created through the plugin registry
// from config blocks exactly as a policy config would: action/state layouts, decode/encode round
// trips, the chunk modes, clamping to the workspace and to every URDF limit, NaN/Inf and shape
// errors, IK, and schema errors with file:line.
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "error_of.hpp"
#include "effector_registry.hpp"

#include "vtla/core/config.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/pose_action.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/rotation6d.hpp"

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

using vtla::test::error_of;

#define EXPECT_HAS(haystack, needle)                                                   \
  do {                                                                                 \
    const std::string h_ = (haystack);                                                 \
    EXPECT_NE(h_.find(needle), std::string::npos) << "missing '" << (needle) << "' in: " << h_; \
  } while (0)

vtla::PluginRegistry& registry() { return effector_registry(); }

// Config blocks are parsed under this name, so errors can be checked for file:line.
std::shared_ptr<vtla::EndEffector> make(const std::string& yaml) {
  return registry().create_end_effector(vtla::parse_yaml(yaml, "effector_test.yaml"), {});
}

// A big box, for tests that are not about the workspace.
const char* kNoWorkspace = "workspace_min: [-5, -5, -5]\nworkspace_max: [5, 5, 5]\n";

std::shared_ptr<vtla::EndEffector> gripper(const std::string& extra = "") {
  return make(std::string("type: end_effector.parallel_gripper\n") + kNoWorkspace + extra);
}
std::shared_ptr<vtla::EndEffector> hand(const std::string& extra = "") {
  return make(std::string("type: end_effector.dexterous_hand\n") + kNoWorkspace + extra);
}

// UR5 "tool down" pose away from singularities.
Eigen::VectorXd home_q() {
  Eigen::VectorXd q(6);
  q << 0.3, -1.2, 1.5, -1.9, -1.57, 0.4;
  return q;
}

vtla::RobotState home_state(const vtla::EndEffector& ee) {
  vtla::RobotState s;
  s.arm_q = home_q();
  const auto names = ee.effector_joint_names();
  s.effector_q.resize(static_cast<Eigen::Index>(names.size()));
  for (size_t i = 0; i < names.size(); ++i) {
    const auto& j = ee.model().joint(names[i]);
    s.effector_q[static_cast<Eigen::Index>(i)] = 0.5 * (j.lower + j.upper);
  }
  return s;
}

Eigen::Matrix3d random_rotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

// Random actions within every limit: dp up to 10 cm, any rotation (canonical 6D), the tail
// uniformly within the action space bounds.
Eigen::MatrixXd random_chunk(const vtla::EndEffector& ee, int H, std::mt19937& rng) {
  const auto& as = ee.action_space();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Eigen::MatrixXd chunk(H, as.dim);
  for (int k = 0; k < H; ++k) {
    for (int i = 0; i < 3; ++i) chunk(k, i) = 0.2 * u(rng) - 0.1;
    chunk.row(k).segment<6>(3) = vtla::rotation_to_6d(random_rotation(rng)).transpose();
    for (int i = 9; i < as.dim; ++i) chunk(k, i) = as.low[i] + u(rng) * (as.high[i] - as.low[i]);
  }
  return chunk;
}

Eigen::VectorXd identity_action(const vtla::EndEffector& ee) {
  Eigen::VectorXd a = Eigen::VectorXd::Zero(ee.action_space().dim);
  a.segment<6>(3) << 1, 0, 0, 0, 1, 0;
  for (int i = 9; i < a.size(); ++i) a[i] = 0.5 * (ee.action_space().low[i] + ee.action_space().high[i]);
  return a;
}

double rotation_error(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) { return Eigen::AngleAxisd(A.transpose() * B).angle(); }

// ---------------------------------------------------------------------------------------------
// Layout and description

TEST(ParallelGripper, ActionSpaceIsThePapers10D) {
  auto ee = gripper();
  const auto& as = ee->action_space();
  ASSERT_EQ(as.dim, 10);
  const std::vector<std::string> expected = {"dx", "dy", "dz", "r6d_0", "r6d_1", "r6d_2", "r6d_3", "r6d_4", "r6d_5", "gripper"};
  EXPECT_EQ(as.names, expected);
  ASSERT_EQ(as.low.size(), 10u);
  ASSERT_EQ(as.high.size(), 10u);
  EXPECT_DOUBLE_EQ(as.low[9], 0.0);
  EXPECT_NEAR(as.high[9], 0.085, 1e-12);  // 2 x 42.5 mm finger stroke from the URDF
  EXPECT_DOUBLE_EQ(as.high[0], 10.0);     // dp bound = the (5 m half-width) workspace box
  EXPECT_DOUBLE_EQ(as.low[3], -1.0);
  EXPECT_EQ(ee->arm_chain().dof(), 6);
  EXPECT_EQ(ee->arm_chain().root(), "base_link");
  EXPECT_EQ(ee->arm_chain().tip(), "tcp");
  EXPECT_EQ(ee->effector_joint_names(), (std::vector<std::string>{"left_finger_joint", "right_finger_joint"}));
}

TEST(ParallelGripper, SummaryIsOneLineWithDimsChainAndWidth) {
  const std::string s = gripper()->summary();
  EXPECT_EQ(s.find('\n'), std::string::npos);
  EXPECT_HAS(s, "10-D actions [dx dy dz r6d_0..r6d_5 gripper]");
  EXPECT_HAS(s, "state eef 10-D");
  EXPECT_HAS(s, "base_link -> tcp (6 DoF)");
  EXPECT_HAS(s, "max width 0.085 m");
  EXPECT_HAS(s, "chunk_start");
}

TEST(DexterousHand, ActionSpaceIsThePapers25D) {
  auto ee = hand();
  const auto& as = ee->action_space();
  ASSERT_EQ(as.dim, 25);
  EXPECT_EQ(as.names[8], "r6d_5");
  const auto joints = ee->effector_joint_names();
  ASSERT_EQ(joints.size(), 16u);
  for (int i = 0; i < 16; ++i) {
    EXPECT_EQ(as.names[9 + i], joints[i]);
    const auto& j = ee->model().joint(joints[i]);
    ASSERT_TRUE(j.has_limits) << j.name;
    EXPECT_DOUBLE_EQ(as.low[9 + i], j.lower) << j.name;
    EXPECT_DOUBLE_EQ(as.high[9 + i], j.upper) << j.name;
  }
  EXPECT_EQ(ee->arm_chain().tip(), "palm_center");
  EXPECT_EQ(ee->arm_chain().dof(), 6);
  const std::string s = ee->summary();
  EXPECT_HAS(s, "25-D actions");
  EXPECT_HAS(s, "16 hand joints");
  EXPECT_HAS(s, "state eef 25-D");
}

TEST(DexterousHand, ExplicitJointListSetsTheActionOrder) {
  auto ee = hand("hand_joints: [thumb_joint_0, index_joint_1]\n");
  EXPECT_EQ(ee->action_space().dim, 11);
  EXPECT_EQ(ee->action_space().names[9], "thumb_joint_0");
  EXPECT_EQ(ee->action_space().names[10], "index_joint_1");
  EXPECT_EQ(ee->state_dim(), 11);
}

// ---------------------------------------------------------------------------------------------
// encode_state

TEST(ParallelGripper, EefStateIsPoseR6dAndWidth) {
  auto ee = gripper();
  vtla::RobotState s;
  s.arm_q = home_q();
  s.effector_q = Eigen::Vector2d(0.01, 0.015);
  ASSERT_EQ(ee->state_dim(), 10);
  const Eigen::VectorXd v = ee->encode_state(s);
  ASSERT_EQ(v.size(), 10);
  const Eigen::Isometry3d T = ee->arm_chain().forward(s.arm_q);
  EXPECT_LT((v.head<3>() - T.translation()).norm(), 1e-12);
  EXPECT_LT((v.segment<6>(3) - vtla::rotation_to_6d(T.linear())).norm(), 1e-12);
  EXPECT_NEAR(v[9], 0.025, 1e-12);  // opening = sum of finger travels
  EXPECT_EQ(ee->state_names().front(), "x");
  EXPECT_EQ(ee->state_names().back(), "width");
  EXPECT_LT((ee->tool_pose(s).matrix() - T.matrix()).norm(), 1e-12);
}

TEST(ParallelGripper, JointStateIsArmThenFingers) {
  auto ee = gripper("state: joint\n");
  vtla::RobotState s;
  s.arm_q = home_q();
  s.effector_q = Eigen::Vector2d(0.01, 0.02);
  ASSERT_EQ(ee->state_dim(), 8);
  const Eigen::VectorXd v = ee->encode_state(s);
  ASSERT_EQ(v.size(), 8);
  EXPECT_EQ(v.head(6), s.arm_q);
  EXPECT_EQ(v.tail(2), s.effector_q);
  EXPECT_EQ(ee->state_names()[0], "shoulder_pan_joint");
  EXPECT_EQ(ee->state_names()[7], "right_finger_joint");
}

TEST(DexterousHand, EefAndJointStates) {
  auto eef = hand();
  auto joint = hand("state: joint\n");
  const vtla::RobotState s = home_state(*eef);
  const Eigen::VectorXd a = eef->encode_state(s);
  ASSERT_EQ(eef->state_dim(), 25);
  ASSERT_EQ(a.size(), 25);
  EXPECT_LT((a.head<9>() - vtla::pose_to_vector(eef->arm_chain().forward(s.arm_q))).norm(), 1e-12);
  EXPECT_EQ(a.tail(16), s.effector_q);
  const Eigen::VectorXd b = joint->encode_state(s);
  ASSERT_EQ(joint->state_dim(), 22);
  ASSERT_EQ(b.size(), 22);
  EXPECT_EQ(b.head(6), s.arm_q);
  EXPECT_EQ(b.tail(16), s.effector_q);
  EXPECT_EQ(joint->state_names()[6], eef->effector_joint_names()[0]);
}

TEST(ParallelGripper, WrongStateSizesNameTheShapes) {
  auto ee = gripper();
  vtla::RobotState s;
  s.arm_q = Eigen::VectorXd::Zero(5);
  s.effector_q = Eigen::Vector2d(0.01, 0.01);
  std::string msg = error_of([&] { ee->encode_state(s); });
  EXPECT_HAS(msg, "arm_q has shape [5]");
  EXPECT_HAS(msg, "6 joints");
  s.arm_q = home_q();
  s.effector_q = Eigen::VectorXd::Zero(1);
  msg = error_of([&] { ee->encode_state(s); });
  EXPECT_HAS(msg, "effector_q has shape [1]");
  EXPECT_HAS(msg, "left_finger_joint");
  s.effector_q.resize(0);
  EXPECT_HAS(error_of([&] { ee->encode_state(s); }), "effector_q has shape [0]");  // state needs the fingers
  EXPECT_NO_THROW(ee->decode(identity_action(*ee).transpose(), s));           // decode does not
  s.arm_q[2] = kNaN;
  EXPECT_HAS(error_of([&] { ee->decode(identity_action(*ee).transpose(), s); }), "arm_q[2] (elbow_joint) is not finite");
}

// ---------------------------------------------------------------------------------------------
// decode / encode_action

TEST(ParallelGripper, RoundTripRandomActions) {
  auto ee = gripper("solve_ik: false\n");
  std::mt19937 rng(42);
  const vtla::RobotState s = home_state(*ee);
  const Eigen::MatrixXd chunk = random_chunk(*ee, 32, rng);
  const auto cmds = ee->decode(chunk, s);
  ASSERT_EQ(cmds.size(), 32u);
  for (int k = 0; k < 32; ++k) {
    ASSERT_FALSE(cmds[k].clamped) << "step " << k;
    EXPECT_EQ(cmds[k].arm_q.size(), 0);  // solve_ik: false leaves arm_q empty
    EXPECT_NEAR(cmds[k].gripper_width, chunk(k, 9), 1e-15);
    ASSERT_EQ(cmds[k].effector_q.size(), 2);
    EXPECT_NEAR(cmds[k].effector_q.sum(), chunk(k, 9), 1e-12);  // each finger half the opening
    EXPECT_NEAR(cmds[k].effector_q[0], cmds[k].effector_q[1], 1e-15);
    const Eigen::VectorXd back = ee->encode_action(cmds[k], s);
    EXPECT_LT((back - chunk.row(k).transpose()).cwiseAbs().maxCoeff(), 1e-9) << "step " << k;
  }
}

TEST(DexterousHand, RoundTripRandomActions) {
  auto ee = hand("solve_ik: false\n");
  std::mt19937 rng(43);
  const vtla::RobotState s = home_state(*ee);
  const Eigen::MatrixXd chunk = random_chunk(*ee, 32, rng);
  const auto cmds = ee->decode(chunk, s);
  for (int k = 0; k < 32; ++k) {
    ASSERT_FALSE(cmds[k].clamped) << "step " << k;
    EXPECT_EQ(cmds[k].effector_q, chunk.row(k).tail(16).transpose());
    EXPECT_EQ(cmds[k].gripper_width, 0.0);
    const Eigen::VectorXd back = ee->encode_action(cmds[k], s);
    EXPECT_LT((back - chunk.row(k).transpose()).cwiseAbs().maxCoeff(), 1e-9) << "step " << k;
  }
}

TEST(ParallelGripper, DecodedPosesFollowTheRootFrameFormula) {
  auto ee = gripper();
  std::mt19937 rng(5);
  const vtla::RobotState s = home_state(*ee);
  const Eigen::Isometry3d start = ee->tool_pose(s);
  const Eigen::MatrixXd chunk = random_chunk(*ee, 4, rng);
  const auto cmds = ee->decode(chunk, s);
  for (int k = 0; k < 4; ++k) {
    Eigen::Matrix<double, 6, 1> r6 = chunk.row(k).segment<6>(3).transpose();
    const Eigen::Matrix3d R_rel = vtla::rotation_from_6d(r6);
    EXPECT_LT((cmds[k].tool_pose.linear() - R_rel * start.linear()).norm(), 1e-12);
    EXPECT_LT((cmds[k].tool_pose.translation() - start.translation() - chunk.row(k).head<3>().transpose()).norm(), 1e-12);
  }
}

TEST(ParallelGripper, ChunkStartVersusPrevious) {
  auto cs = gripper();
  auto prev = gripper("relative_to: previous\n");
  const vtla::RobotState s = home_state(*cs);
  const Eigen::Isometry3d start = cs->tool_pose(s);
  Eigen::MatrixXd chunk(5, 10);
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int k = 0; k < 5; ++k) {
    chunk.row(k).head<3>() << 0.01, -0.02, 0.005;
    chunk.row(k).segment<6>(3) = vtla::rotation_to_6d(Rz).transpose();
    chunk(k, 9) = 0.04;
  }
  const auto a = cs->decode(chunk, s);
  const auto b = prev->decode(chunk, s);
  const Eigen::Vector3d dp(0.01, -0.02, 0.005);
  for (int k = 0; k < 5; ++k) {
    // chunk_start: every step is the same single offset from the chunk's start.
    EXPECT_LT((a[k].tool_pose.translation() - (start.translation() + dp)).norm(), 1e-12) << k;
    EXPECT_LT(rotation_error(a[k].tool_pose.linear(), Rz * start.linear()), 1e-9) << k;
    // previous: offsets accumulate.
    EXPECT_LT((b[k].tool_pose.translation() - (start.translation() + (k + 1) * dp)).norm(), 1e-12) << k;
    const Eigen::Matrix3d Rk = Eigen::AngleAxisd(0.1 * (k + 1), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    EXPECT_LT(rotation_error(b[k].tool_pose.linear(), Rk * start.linear()), 1e-9) << k;
    // and each step of `previous` is the action relative to the step before.
    const Eigen::Isometry3d ref = k == 0 ? start : b[k - 1].tool_pose;
    EXPECT_LT((vtla::pose_action_between(ref, b[k].tool_pose) - chunk.row(k).head<9>().transpose()).norm(), 1e-9) << k;
  }
  EXPECT_HAS(prev->summary(), "relative to previous");
}

TEST(ParallelGripper, WorkspaceClampsThePositionAndFlagsIt) {
  auto probe = gripper();
  const vtla::RobotState s = home_state(*probe);
  const Eigen::Vector3d p0 = probe->tool_pose(s).translation();
  // A box 5 cm around the start in every direction.
  auto fmt = [](const Eigen::Vector3d& v) {
    return "[" + std::to_string(v.x()) + ", " + std::to_string(v.y()) + ", " + std::to_string(v.z()) + "]";
  };
  const Eigen::Vector3d lo = p0 - Eigen::Vector3d::Constant(0.05), hi = p0 + Eigen::Vector3d::Constant(0.05);
  auto ee = make("type: end_effector.parallel_gripper\nworkspace_min: " + fmt(lo) + "\nworkspace_max: " + fmt(hi) + "\n");
  const Eigen::Vector3d lo_used = lo, hi_used = hi;
  Eigen::MatrixXd chunk(3, 10);
  for (int k = 0; k < 3; ++k) chunk.row(k) = identity_action(*ee).transpose();
  chunk.row(0).head<3>() << 0.02, 0.0, -0.01;  // inside
  chunk.row(1).head<3>() << 0.2, -0.3, 0.0;    // beyond +x and -y
  chunk.row(2).head<3>() << 0.0, 0.0, -1.0;    // below the floor of the box
  const auto cmds = ee->decode(chunk, s);
  EXPECT_FALSE(cmds[0].clamped);
  EXPECT_LT((cmds[0].tool_pose.translation() - (p0 + Eigen::Vector3d(0.02, 0, -0.01))).norm(), 1e-9);
  EXPECT_TRUE(cmds[1].clamped);
  // to_string rounds the bounds to 6 decimals; compare against what the box really is.
  EXPECT_NEAR(cmds[1].tool_pose.translation().x(), std::stod(std::to_string(hi_used.x())), 1e-12);
  EXPECT_NEAR(cmds[1].tool_pose.translation().y(), std::stod(std::to_string(lo_used.y())), 1e-12);
  EXPECT_NEAR(cmds[1].tool_pose.translation().z(), p0.z(), 1e-12);
  EXPECT_TRUE(cmds[2].clamped);
  EXPECT_NEAR(cmds[2].tool_pose.translation().z(), std::stod(std::to_string(lo_used.z())), 1e-12);
  EXPECT_NEAR(cmds[2].tool_pose.translation().x(), p0.x(), 1e-12);
}

TEST(ParallelGripper, GripperWidthIsClampedToZeroAndTheUrdfStroke) {
  auto ee = gripper();
  const vtla::RobotState s = home_state(*ee);
  Eigen::MatrixXd chunk(5, 10);
  const double widths[] = {-0.01, 0.0, 0.04, 0.085, 0.2};
  for (int k = 0; k < 5; ++k) {
    chunk.row(k) = identity_action(*ee).transpose();
    chunk(k, 9) = widths[k];
  }
  const auto cmds = ee->decode(chunk, s);
  EXPECT_TRUE(cmds[0].clamped);
  EXPECT_EQ(cmds[0].gripper_width, 0.0);
  EXPECT_EQ(cmds[0].effector_q, Eigen::Vector2d(0.0, 0.0));
  EXPECT_FALSE(cmds[1].clamped);
  EXPECT_FALSE(cmds[2].clamped);
  EXPECT_NEAR(cmds[2].gripper_width, 0.04, 1e-15);
  EXPECT_NEAR(cmds[2].effector_q[0], 0.02, 1e-15);
  EXPECT_FALSE(cmds[3].clamped);
  EXPECT_TRUE(cmds[4].clamped);
  EXPECT_NEAR(cmds[4].gripper_width, 0.085, 1e-15);
  EXPECT_NEAR(cmds[4].effector_q[0], 0.0425, 1e-15);
  EXPECT_NEAR(cmds[4].effector_q[1], 0.0425, 1e-15);
}

TEST(DexterousHand, EveryJointIsClampedAtBothLimits) {
  auto ee = hand();
  const vtla::RobotState s = home_state(*ee);
  const auto names = ee->effector_joint_names();
  ASSERT_EQ(names.size(), 16u);
  for (int i = 0; i < 16; ++i) {
    const auto& j = ee->model().joint(names[i]);
    Eigen::MatrixXd chunk(3, 25);
    for (int k = 0; k < 3; ++k) chunk.row(k) = identity_action(*ee).transpose();
    chunk(0, 9 + i) = j.lower - 0.1;
    chunk(1, 9 + i) = j.upper + 0.1;
    chunk(2, 9 + i) = j.lower + 0.25 * (j.upper - j.lower);
    const auto cmds = ee->decode(chunk, s);
    EXPECT_TRUE(cmds[0].clamped) << names[i];
    EXPECT_EQ(cmds[0].effector_q[i], j.lower) << names[i];
    EXPECT_TRUE(cmds[1].clamped) << names[i];
    EXPECT_EQ(cmds[1].effector_q[i], j.upper) << names[i];
    EXPECT_FALSE(cmds[2].clamped) << names[i];
    EXPECT_EQ(cmds[2].effector_q[i], chunk(2, 9 + i)) << names[i];
    // The other joints are untouched.
    for (int o = 0; o < 16; ++o)
      if (o != i) EXPECT_EQ(cmds[0].effector_q[o], chunk(0, 9 + o)) << names[i] << " moved " << names[o];
  }
}

TEST(ParallelGripper, NanAndInfAreRejectedNamingStepAndDimension) {
  auto ee = gripper();
  const vtla::RobotState s = home_state(*ee);
  Eigen::MatrixXd chunk(4, 10);
  for (int k = 0; k < 4; ++k) chunk.row(k) = identity_action(*ee).transpose();
  chunk(2, 1) = kNaN;
  std::string msg = error_of([&] { ee->decode(chunk, s); });
  EXPECT_HAS(msg, "end_effector.parallel_gripper");
  EXPECT_HAS(msg, "step 2");
  EXPECT_HAS(msg, "'dy'");
  EXPECT_HAS(msg, "NaN");
  chunk(2, 1) = 0.0;
  chunk(3, 9) = kInf;
  msg = error_of([&] { ee->decode(chunk, s); });
  EXPECT_HAS(msg, "step 3");
  EXPECT_HAS(msg, "'gripper'");
  EXPECT_HAS(msg, "Inf");
  chunk(3, 9) = 0.01;
  chunk(0, 5) = -kInf;
  msg = error_of([&] { ee->decode(chunk, s); });
  EXPECT_HAS(msg, "step 0");
  EXPECT_HAS(msg, "'r6d_2'");
}

TEST(DexterousHand, NanInAHandJointNamesTheJoint) {
  auto ee = hand();
  const vtla::RobotState s = home_state(*ee);
  Eigen::MatrixXd chunk(2, 25);
  for (int k = 0; k < 2; ++k) chunk.row(k) = identity_action(*ee).transpose();
  chunk(1, 24) = kNaN;
  const std::string msg = error_of([&] { ee->decode(chunk, s); });
  EXPECT_HAS(msg, "step 1");
  EXPECT_HAS(msg, "'" + ee->effector_joint_names().back() + "'");
  EXPECT_HAS(msg, "column 24");
}

TEST(ParallelGripper, WrongActionWidthNamesTheShape) {
  auto ee = gripper();
  const vtla::RobotState s = home_state(*ee);
  const std::string msg = error_of([&] { ee->decode(Eigen::MatrixXd::Zero(4, 9), s); });
  EXPECT_HAS(msg, "[4, 9]");
  EXPECT_HAS(msg, "[H, 10]");
  EXPECT_HAS(error_of([&] { hand()->decode(Eigen::MatrixXd::Zero(2, 10), s); }), "[H, 25]");
}

TEST(DexterousHand, EncodeActionChecksTheTarget) {
  auto ee = hand();
  const vtla::RobotState s = home_state(*ee);
  vtla::EffectorCommand target;
  target.tool_pose = ee->tool_pose(s);
  target.effector_q = Eigen::VectorXd::Zero(3);
  EXPECT_HAS(error_of([&] { ee->encode_action(target, s); }), "effector_q has shape [3]");
  target.effector_q = s.effector_q;
  const Eigen::VectorXd a = ee->encode_action(target, s);
  EXPECT_LT((a - identity_action(*ee)).head<9>().norm(), 1e-12);  // target == reference: no motion
}

// ---------------------------------------------------------------------------------------------
// IK

void check_ik(const vtla::EndEffector& ee, const vtla::RobotState& s) {
  // Reachable targets by construction: FK of joint configurations along a path away from home.
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  Eigen::VectorXd delta(6);
  for (int i = 0; i < 6; ++i) delta[i] = u(rng);
  const int H = 8;
  const Eigen::Isometry3d start = ee.tool_pose(s);
  Eigen::MatrixXd chunk(H, ee.action_space().dim);
  std::vector<Eigen::Isometry3d> targets;
  for (int k = 0; k < H; ++k) {
    const Eigen::Isometry3d T = ee.arm_chain().forward(s.arm_q + delta * (k + 1) / H);
    targets.push_back(T);
    chunk.row(k) = identity_action(ee).transpose();
    chunk.row(k).head<9>() = vtla::pose_action_between(start, T).transpose();
  }
  const auto cmds = ee.decode(chunk, s);
  for (int k = 0; k < H; ++k) {
    ASSERT_EQ(cmds[k].arm_q.size(), 6) << k;
    EXPECT_TRUE(cmds[k].ik_converged) << k;
    EXPECT_TRUE(ee.arm_chain().within_limits(cmds[k].arm_q, 1e-12)) << k;
    const Eigen::Isometry3d fk = ee.arm_chain().forward(cmds[k].arm_q);
    EXPECT_LT((fk.translation() - cmds[k].tool_pose.translation()).norm(), 1e-4) << k;
    EXPECT_LT(rotation_error(fk.linear(), cmds[k].tool_pose.linear()), 1e-3) << k;
    EXPECT_LT((cmds[k].tool_pose.translation() - targets[k].translation()).norm(), 1e-9) << k;
  }
}

TEST(ParallelGripper, SolveIkReachesTheCommandedPoses) {
  auto ee = gripper();  // solve_ik is on by default
  check_ik(*ee, home_state(*ee));
  EXPECT_HAS(ee->summary(), "IK on");
  EXPECT_HAS(gripper("solve_ik: false\n")->summary(), "IK off");
}

TEST(DexterousHand, SolveIkReachesTheCommandedPoses) {
  auto ee = hand("solve_ik: true\nrelative_to: chunk_start\n");
  check_ik(*ee, home_state(*ee));
}

TEST(ParallelGripper, UnreachableTargetIsReportedNotThrown) {
  auto ee = gripper("solve_ik: true\n");
  const vtla::RobotState s = home_state(*ee);
  Eigen::MatrixXd chunk = identity_action(*ee).transpose();
  chunk(0, 0) = 3.0;  // 3 m away: beyond the UR5's reach
  const auto cmds = ee->decode(chunk, s);
  ASSERT_EQ(cmds[0].arm_q.size(), 6);
  EXPECT_FALSE(cmds[0].ik_converged);
}

TEST(ParallelGripper, DecodePosesIsDecodeWithoutIk) {
  auto ee = gripper();
  const vtla::RobotState s = home_state(*ee);
  std::mt19937 rng(4);
  const Eigen::MatrixXd chunk = random_chunk(*ee, 6, rng);
  const auto full = ee->decode(chunk, s), poses = ee->decode_poses(chunk, s);
  ASSERT_EQ(poses.size(), full.size());
  for (size_t k = 0; k < full.size(); ++k) {
    EXPECT_EQ(full[k].arm_q.size(), 6) << k;
    EXPECT_EQ(poses[k].arm_q.size(), 0) << k;
    EXPECT_FALSE(poses[k].ik_converged) << k;
    EXPECT_TRUE(poses[k].tool_pose.isApprox(full[k].tool_pose, 1e-15)) << k;
    EXPECT_EQ(poses[k].gripper_width, full[k].gripper_width) << k;
    EXPECT_EQ(poses[k].effector_q, full[k].effector_q) << k;
    EXPECT_EQ(poses[k].clamped, full[k].clamped) << k;
  }
}

TEST(DexterousHand, DecodingConfigHoldsTheKeysThatDecideDecoding) {
  auto ee = hand("relative_to: previous\n");
  const vtla::ConfigNode c = ee->decoding_config();
  EXPECT_EQ(c.keys(), (std::vector<std::string>{"root_link", "tip_link", "state", "relative_to", "workspace_min", "workspace_max"}));
  EXPECT_EQ(c.at("relative_to").as_string(), "previous");
  EXPECT_HAS(c.at("relative_to").loc().str(), "effector_test.yaml:");  // where the value was set
  EXPECT_EQ(c.at("workspace_max").as_float_list(), (std::vector<double>{5, 5, 5}));
  EXPECT_EQ(c.at("state").as_string(), "eef");  // a default, filled in by the schema
}

// ---------------------------------------------------------------------------------------------
// Configuration errors

TEST(ParallelGripper, SchemaRejectsBadChoicesAndUnknownKeysWithFileLine) {
  std::string msg = error_of([] { make("type: end_effector.parallel_gripper\nstate: foo\n"); });
  EXPECT_HAS(msg, "effector_test.yaml:2");
  EXPECT_HAS(msg, "foo");
  msg = error_of([] { make("type: end_effector.parallel_gripper\nsolve_ik: true\nrelative_to: absolute\n"); });
  EXPECT_HAS(msg, "effector_test.yaml:3");
  msg = error_of([] { make("type: end_effector.parallel_gripper\nworkspace_minimum: [0, 0, 0]\n"); });
  EXPECT_HAS(msg, "effector_test.yaml:2");
  EXPECT_HAS(msg, "workspace_minimum");
  msg = error_of([] { make("type: end_effector.dexterous_hand\n\nik_max_iterations: 0\n"); });
  EXPECT_HAS(msg, "effector_test.yaml:3");
}

TEST(ParallelGripper, BadUrdfLinksAndJointsNameTheKey) {
  std::string msg = error_of([] { make("type: end_effector.parallel_gripper\nurdf: robots/no_such_robot.urdf\n"); });
  EXPECT_HAS(msg, "effector_test.yaml:2");
  EXPECT_HAS(msg, "no_such_robot.urdf");
  msg = error_of([] { make("type: end_effector.parallel_gripper\ntip_link: no_such_link\n"); });
  EXPECT_HAS(msg, "effector_test.yaml:2");
  EXPECT_HAS(msg, "no_such_link");
  msg = error_of([] { make("type: end_effector.parallel_gripper\nfinger_joints: [elbow_joint]\n"); });
  EXPECT_HAS(msg, "effector_test.yaml:2");
  EXPECT_HAS(msg, "prismatic");
  msg = error_of([] { make("type: end_effector.parallel_gripper\nfinger_joints: [left_finger_jnt]\n"); });
  EXPECT_HAS(msg, "left_finger_jnt");
  msg = error_of([] { make("type: end_effector.parallel_gripper\nworkspace_min: [0, 0, 1]\nworkspace_max: [1, 1, 0.5]\n"); });
  EXPECT_HAS(msg, "effector_test.yaml:2");
  EXPECT_HAS(msg, "min z = 1 is above max z = 0.5");
  msg = error_of([] { make("type: end_effector.parallel_gripper\nworkspace_min: [0, 0]\n"); });
  EXPECT_HAS(msg, "3 values");
  // The gripper URDF has no hand: the hand's default TCP does not exist there.
  msg = error_of([] { make("type: end_effector.dexterous_hand\nurdf: robots/ur5_gripper.urdf\n"); });
  EXPECT_HAS(msg, "palm_center");
}

TEST(DexterousHand, BadHandJointsNameTheKey) {
  std::string msg = error_of([] { make("type: end_effector.dexterous_hand\nhand_joints: [index_joint_0, wrist_2_joint]\n"); });
  EXPECT_HAS(msg, "effector_test.yaml:2");
  EXPECT_HAS(msg, "wrist_2_joint");
  EXPECT_HAS(msg, "arm chain");
  msg = error_of([] { make("type: end_effector.dexterous_hand\nhand_joints: [index_joint_0, index_joint_0]\n"); });
  EXPECT_HAS(msg, "listed twice");
  msg = error_of([] { make("type: end_effector.dexterous_hand\nhand_joints: [palm_center_joint]\n"); });
  EXPECT_HAS(msg, "not a movable joint");
}

}  // namespace
