// RobotModel / KinematicChain against the robots in configs/robots: UR5 FK against an independent
// closed-form DH product, Jacobian against finite differences, DLS IK convergence and failure,
// joint-limit clamping, chain and parse errors, the gripper / hand / combined models.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "vtla/core/error.hpp"
#include "vtla/core/kinematics.hpp"

namespace {

const std::string kRobots = std::string(VTLA_SOURCE_DIR) + "/configs/robots/";
constexpr double kPi = 3.14159265358979323846;

const vtla::RobotModel& ur5() {
  static const vtla::RobotModel m = vtla::RobotModel::from_file(kRobots + "ur5.urdf");
  return m;
}

// Closed-form UR5 FK from the standard DH table, written independently of the URDF:
// T = prod_i Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i).
Eigen::Matrix4d ur5_dh_fk(const Eigen::VectorXd& q) {
  const double d[6] = {0.089159, 0.0, 0.0, 0.10915, 0.09465, 0.0823};
  const double a[6] = {0.0, -0.425, -0.39225, 0.0, 0.0, 0.0};
  const double alpha[6] = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2, 0.0};
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  for (int i = 0; i < 6; ++i) {
    const double ct = std::cos(q[i]), st = std::sin(q[i]);
    const double ca = std::cos(alpha[i]), sa = std::sin(alpha[i]);
    Eigen::Matrix4d A;
    A << ct, -st * ca, st * sa, a[i] * ct,  //
        st, ct * ca, -ct * sa, a[i] * st,   //
        0, sa, ca, d[i],                    //
        0, 0, 0, 1;
    T = T * A;
  }
  return T;
}

Eigen::VectorXd random_within(const vtla::KinematicChain& c, std::mt19937_64& rng) {
  Eigen::VectorXd q(c.dof());
  const Eigen::VectorXd lo = c.lower(), hi = c.upper();
  for (int i = 0; i < c.dof(); ++i) {
    const double l = std::isfinite(lo[i]) ? lo[i] : -kPi, h = std::isfinite(hi[i]) ? hi[i] : kPi;
    q[i] = std::uniform_real_distribution<double>(l, h)(rng);
  }
  return q;
}

double rotation_distance(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(Eigen::Quaterniond(A * B.transpose()).normalized()).angle();
}

template <typename F>
std::string error_text(F&& f) {
  try {
    f();
  } catch (const vtla::Error& e) {
    return e.what();
  }
  return "<no vtla::Error thrown>";
}

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

int count_pads(const vtla::RobotModel& m) {
  int n = 0;
  for (const auto& l : m.links())
    if (l.name.size() > 4 && l.name.compare(l.name.size() - 4, 4, "_pad") == 0) ++n;
  return n;
}

int count_movable(const vtla::RobotModel& m) {
  int n = 0;
  for (const auto& j : m.joints())
    if (j.type == vtla::JointType::Revolute || j.type == vtla::JointType::Continuous ||
        j.type == vtla::JointType::Prismatic)
      ++n;
  return n;
}

// Finite-difference check of the geometric Jacobian: linear rows against central differences of
// the tip position, angular rows against log(R(q+h) R(q-h)^T) / 2h.
double jacobian_fd_error(const vtla::KinematicChain& c, const Eigen::VectorXd& q) {
  const double h = 1e-6;
  const Eigen::MatrixXd J = c.jacobian(q);
  Eigen::MatrixXd Jfd(6, c.dof());
  for (int i = 0; i < c.dof(); ++i) {
    Eigen::VectorXd qp = q, qm = q;
    qp[i] += h;
    qm[i] -= h;
    const Eigen::Isometry3d Tp = c.forward(qp), Tm = c.forward(qm);
    Jfd.block<3, 1>(0, i) = (Tp.translation() - Tm.translation()) / (2 * h);
    const Eigen::AngleAxisd aa(Eigen::Quaterniond(Tp.linear() * Tm.linear().transpose()).normalized());
    Jfd.block<3, 1>(3, i) = aa.angle() * aa.axis() / (2 * h);
  }
  return (J - Jfd).cwiseAbs().maxCoeff();
}

// ------------------------------------------------------------------------------------------------

TEST(kinematics_model, Ur5Structure) {
  const auto& m = ur5();
  EXPECT_EQ(m.name(), "ur5");
  EXPECT_EQ(m.root_link(), "base_link");
  for (const char* l : {"base_link", "shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link",
                        "wrist_2_link", "wrist_3_link", "tool0"})
    EXPECT_TRUE(m.has_link(l)) << l;
  EXPECT_EQ(m.leaf_links(), std::vector<std::string>{"tool0"});
  const auto c = m.chain("tool0");
  EXPECT_EQ(c.root(), "base_link");
  EXPECT_EQ(c.joint_names(),
            (std::vector<std::string>{"shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint",
                                      "wrist_2_joint", "wrist_3_joint"}));
  const double masses[6] = {3.7, 8.393, 2.275, 1.219, 1.219, 0.1879};
  const char* links[6] = {"shoulder_link", "upper_arm_link", "forearm_link", "wrist_1_link", "wrist_2_link",
                          "wrist_3_link"};
  for (int i = 0; i < 6; ++i) {
    const auto it = std::find_if(m.links().begin(), m.links().end(),
                                 [&](const vtla::LinkInfo& l) { return l.name == links[i]; });
    ASSERT_NE(it, m.links().end());
    EXPECT_DOUBLE_EQ(it->mass, masses[i]) << links[i];
    EXPECT_TRUE(it->has_visual && it->has_collision) << links[i];
  }
  for (const auto& j : c.joints()) {
    EXPECT_EQ(j.type, vtla::JointType::Revolute);
    EXPECT_TRUE(j.has_limits);
    EXPECT_DOUBLE_EQ(j.lower, -2 * kPi);
    EXPECT_DOUBLE_EQ(j.upper, 2 * kPi);
    EXPECT_GT(j.velocity, 3.0);
    EXPECT_GT(j.effort, 0.0);
  }
  EXPECT_STREQ(vtla::joint_type_name(vtla::JointType::Prismatic), "prismatic");
  EXPECT_EQ(m.joint("elbow_joint").child_link, "forearm_link");
}

TEST(kinematics_chain, Ur5ForwardMatchesClosedFormDh) {
  const auto c = ur5().chain("tool0");
  std::mt19937_64 rng(1);
  double worst_pos = 0.0, worst_rot = 0.0;
  for (int k = 0; k < 100; ++k) {
    const Eigen::VectorXd q = random_within(c, rng);
    const Eigen::Isometry3d T = c.forward(q);
    const Eigen::Matrix4d D = ur5_dh_fk(q);
    worst_pos = std::max(worst_pos, (T.translation() - D.block<3, 1>(0, 3)).cwiseAbs().maxCoeff());
    worst_rot = std::max(worst_rot, (T.linear() - D.block<3, 3>(0, 0)).cwiseAbs().maxCoeff());
  }
  std::printf("UR5 FK vs closed-form DH, 100 random q: max abs error position %.3e m, rotation %.3e\n", worst_pos,
              worst_rot);
  RecordProperty("fk_max_position_error", std::to_string(worst_pos));
  RecordProperty("fk_max_rotation_error", std::to_string(worst_rot));
  EXPECT_LT(worst_pos, 1e-9);
  EXPECT_LT(worst_rot, 1e-9);

  // The zero pose of the DH model: the arm stretched out along -x, tool pointing along -y.
  const Eigen::Isometry3d T0 = c.forward(Eigen::VectorXd::Zero(6));
  EXPECT_NEAR(T0.translation().x(), -0.425 - 0.39225, 1e-12);
  EXPECT_NEAR(T0.translation().y(), -0.10915 - 0.0823, 1e-12);
  EXPECT_NEAR(T0.translation().z(), 0.089159 - 0.09465, 1e-12);
}

TEST(kinematics_chain, JacobianMatchesFiniteDifferences) {
  std::mt19937_64 rng(2);
  const auto arm = ur5().chain("tool0");
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) worst = std::max(worst, jacobian_fd_error(arm, random_within(arm, rng)));
  std::printf("UR5 Jacobian vs central differences, 20 random q: max abs error %.3e\n", worst);
  EXPECT_LT(worst, 1e-6);

  // Prismatic joints (the gripper on the arm) and a mid-chain tip.
  const auto gm = vtla::RobotModel::from_file(kRobots + "ur5_gripper.urdf");
  const auto pad = gm.chain("left_pad");
  ASSERT_EQ(pad.dof(), 7);
  EXPECT_EQ(pad.joints().back().type, vtla::JointType::Prismatic);
  for (int k = 0; k < 10; ++k) EXPECT_LT(jacobian_fd_error(pad, random_within(pad, rng)), 1e-6);
  const auto elbow = ur5().chain("forearm_link", "shoulder_link");
  ASSERT_EQ(elbow.dof(), 2);
  for (int k = 0; k < 10; ++k) EXPECT_LT(jacobian_fd_error(elbow, random_within(elbow, rng)), 1e-6);
}

// Reachable targets (FK of random joint vectors): from a perturbed seed, and from the default
// (mid-range) seed relying on the random restarts.
void ik_convergence(bool perturbed_seed) {
  const auto c = ur5().chain("tool0");
  std::mt19937_64 rng(perturbed_seed ? 3 : 4);
  std::normal_distribution<double> noise(0.0, 0.3);
  vtla::IkOptions opt;
  int converged = 0, total_iterations = 0, total_attempts = 0, worst_iterations = 0;
  double worst_pos = 0.0, worst_rot = 0.0;
  const int n = 100;
  for (int k = 0; k < n; ++k) {
    const Eigen::VectorXd q_true = random_within(c, rng);
    const Eigen::Isometry3d target = c.forward(q_true);
    Eigen::VectorXd seed;
    if (perturbed_seed) {
      seed = q_true;
      for (int i = 0; i < seed.size(); ++i) seed[i] += noise(rng);
    }
    opt.seed = static_cast<uint64_t>(k);
    const vtla::IkResult r = c.inverse(target, seed, opt);
    ASSERT_EQ(r.q.size(), 6);
    // Judge by an independent FK evaluation, not by the solver's own report.
    const Eigen::Isometry3d T = c.forward(r.q);
    const double pe = (T.translation() - target.translation()).norm();
    const double re = rotation_distance(target.linear(), T.linear());
    const bool ok = r.converged && pe < 1e-4 && re < 1e-3 && c.within_limits(r.q);
    EXPECT_TRUE(ok) << "target " << k << ": " << r.message << " (position " << pe << " m, rotation " << re
                    << " rad)";
    if (ok) ++converged;
    EXPECT_NEAR(r.position_error, pe, 1e-9);
    worst_pos = std::max(worst_pos, pe);
    worst_rot = std::max(worst_rot, re);
    total_iterations += r.iterations;
    total_attempts += r.attempts;
    worst_iterations = std::max(worst_iterations, r.iterations);
  }
  std::printf("UR5 IK (%s seed), %d targets: converged %d/%d (%.0f%%), mean iterations %.1f (max %d), "
              "mean attempts %.2f, worst position error %.2e m, worst rotation error %.2e rad\n",
              perturbed_seed ? "perturbed" : "default", n, converged, n, 100.0 * converged / n,
              double(total_iterations) / n, worst_iterations, double(total_attempts) / n, worst_pos, worst_rot);
  EXPECT_EQ(converged, n);
}

TEST(kinematics_chain, IkConvergesFromPerturbedSeed) { ik_convergence(true); }
TEST(kinematics_chain, IkConvergesFromDefaultSeedWithRestarts) { ik_convergence(false); }

TEST(kinematics_chain, IkIsDeterministicForAGivenSeed) {
  const auto c = ur5().chain("tool0");
  Eigen::VectorXd q(6);
  q << 0.3, -1.2, 1.4, -0.5, 1.1, 0.2;
  const Eigen::Isometry3d target = c.forward(q);
  vtla::IkOptions opt;
  opt.seed = 99;
  const auto a = c.inverse(target, {}, opt), b = c.inverse(target, {}, opt);
  EXPECT_EQ(a.q, b.q);
  EXPECT_EQ(a.iterations, b.iterations);
}

TEST(kinematics_chain, IkRejectsUnreachableTarget) {
  const auto c = ur5().chain("tool0");
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(3.0, 0.0, 0.0);
  const vtla::IkResult r = c.inverse(far);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(contains(r.message, "reach")) << r.message;
  EXPECT_TRUE(contains(r.message, "3 m")) << r.message;
  EXPECT_EQ(r.q.size(), 6);
  EXPECT_GT(r.position_error, 1.0);
  std::printf("3 m target: %s\n", r.message.c_str());

  // Inside the (loose) reach bound of 1.19 m but outside the real workspace (~0.95 m): the solver
  // runs, fails, and says by how much.
  far.translation() = Eigen::Vector3d(0.0, 1.1, 0.3);
  vtla::IkOptions opt;
  opt.restarts = 3;
  const vtla::IkResult s = c.inverse(far, {}, opt);
  EXPECT_FALSE(s.converged);
  EXPECT_TRUE(contains(s.message, "position error")) << s.message;
  EXPECT_TRUE(contains(s.message, "rotation error")) << s.message;
  EXPECT_EQ(s.attempts, 4);
  EXPECT_GT(s.position_error, 0.05);
  std::printf("1.14 m target: %s\n", s.message.c_str());
}

TEST(kinematics_chain, IkRespectsLimitsAndPositionOnlyMode) {
  // A hand finger: 4 joints, so position-only (rotation_weight = 0) IK of the fingertip.
  const auto hand = vtla::RobotModel::from_file(kRobots + "dexterous_hand.urdf");
  const auto c = hand.chain("index_tip");
  ASSERT_EQ(c.dof(), 4);
  std::mt19937_64 rng(5);
  vtla::IkOptions opt;
  opt.rotation_weight = 0.0;
  int converged = 0;
  for (int k = 0; k < 50; ++k) {
    const Eigen::VectorXd q_true = random_within(c, rng);
    const auto r = c.inverse(c.forward(q_true), {}, opt);
    EXPECT_TRUE(c.within_limits(r.q));
    if (r.converged && (c.forward(r.q).translation() - c.forward(q_true).translation()).norm() < 1e-4) ++converged;
  }
  std::printf("index fingertip position IK, 50 targets: converged %d/50\n", converged);
  EXPECT_EQ(converged, 50);

  // A target the finger can only approach: curled backwards past its limits. The iterate stays
  // within limits and the failure is reported.
  Eigen::Isometry3d behind = c.forward(Eigen::VectorXd::Zero(4));
  behind.translation() += Eigen::Vector3d(-0.08, 0.0, -0.05);
  opt.restarts = 2;
  const auto r = c.inverse(behind, {}, opt);
  EXPECT_FALSE(r.converged);
  EXPECT_TRUE(c.within_limits(r.q, 1e-12));
  EXPECT_FALSE(contains(r.message, "rotation error")) << r.message;
}

TEST(kinematics_chain, ClampsEveryJointAtEachLimit) {
  for (const char* file : {"ur5.urdf", "dexterous_hand.urdf", "parallel_gripper.urdf"}) {
    const auto m = vtla::RobotModel::from_file(kRobots + file);
    std::vector<vtla::KinematicChain> chains;
    for (const auto& leaf : m.leaf_links()) chains.push_back(m.chain(leaf));
    int checked = 0;
    for (const auto& c : chains) {
      const Eigen::VectorXd lo = c.lower(), hi = c.upper();
      const Eigen::VectorXd mid = (lo + hi) / 2;
      for (int i = 0; i < c.dof(); ++i) {
        ASSERT_TRUE(std::isfinite(lo[i]) && std::isfinite(hi[i]));
        Eigen::VectorXd below = mid, above = mid;
        below[i] = lo[i] - 0.5;
        above[i] = hi[i] + 0.5;
        EXPECT_FALSE(c.within_limits(below));
        EXPECT_FALSE(c.within_limits(above));
        const Eigen::VectorXd cb = c.clamp(below), ca = c.clamp(above);
        EXPECT_EQ(cb[i], lo[i]) << file << " " << c.joints()[i].name;
        EXPECT_EQ(ca[i], hi[i]) << file << " " << c.joints()[i].name;
        for (int j = 0; j < c.dof(); ++j) {
          if (j != i) EXPECT_EQ(cb[j], mid[j]);
        }
        EXPECT_TRUE(c.within_limits(cb));
        EXPECT_TRUE(c.within_limits(ca));
        EXPECT_TRUE(c.within_limits(below, 0.6));  // tolerance
        ++checked;
      }
    }
    EXPECT_GT(checked, 0) << file;
  }
}

TEST(kinematics_chain, ContinuousJointsAreUnlimited) {
  const std::string xml = R"(<robot name="wheel">
    <link name="a"/><link name="b"/>
    <joint name="spin" type="continuous"><parent link="a"/><child link="b"/>
      <origin xyz="0 0 0.1"/><axis xyz="0 0 2"/></joint>
  </robot>)";
  const auto m = vtla::RobotModel::from_string(xml);
  const auto c = m.chain("b");
  ASSERT_EQ(c.dof(), 1);
  EXPECT_FALSE(c.joints()[0].has_limits);
  EXPECT_TRUE(c.joints()[0].axis.isApprox(Eigen::Vector3d::UnitZ()));  // normalised
  EXPECT_EQ(c.lower()[0], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(c.upper()[0], std::numeric_limits<double>::infinity());
  Eigen::VectorXd q(1);
  q << 100.0;
  EXPECT_EQ(c.clamp(q)[0], 100.0);
  EXPECT_TRUE(c.within_limits(q));
  EXPECT_NEAR(c.reach(), 0.1, 1e-15);
}

TEST(kinematics_chain, BadJointVectorsThrow) {
  const auto c = ur5().chain("tool0");
  const std::string wrong = error_text([&] { c.forward(Eigen::VectorXd::Zero(5)); });
  EXPECT_TRUE(contains(wrong, "expected 6")) << wrong;
  EXPECT_TRUE(contains(wrong, "5 values")) << wrong;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(6);
  q[2] = std::numeric_limits<double>::quiet_NaN();
  const std::string nan = error_text([&] { c.jacobian(q); });
  EXPECT_TRUE(contains(nan, "elbow_joint")) << nan;
  EXPECT_THROW(c.clamp(q), vtla::Error);
  EXPECT_THROW(c.within_limits(q), vtla::Error);
  EXPECT_THROW(c.inverse(Eigen::Isometry3d::Identity(), q), vtla::Error);
  EXPECT_THROW(c.inverse(Eigen::Isometry3d::Identity(), Eigen::VectorXd::Zero(7)), vtla::Error);
  q[2] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(c.forward(q), vtla::Error);
  Eigen::Isometry3d bad = Eigen::Isometry3d::Identity();
  bad.translation().x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(c.inverse(bad), vtla::Error);
  Eigen::Isometry3d skew = Eigen::Isometry3d::Identity();
  skew.linear()(0, 1) = 0.5;
  EXPECT_THROW(c.inverse(skew), vtla::Error);
}

TEST(kinematics_model, ChainErrorsNameTheLinks) {
  const auto& m = ur5();
  const std::string missing = error_text([&] { m.chain("no_such_link"); });
  EXPECT_TRUE(contains(missing, "no_such_link")) << missing;
  EXPECT_TRUE(contains(missing, "wrist_3_link")) << missing;  // lists the available links
  const std::string bad_root = error_text([&] { m.chain("tool0", "nowhere"); });
  EXPECT_TRUE(contains(bad_root, "nowhere")) << bad_root;
  const std::string upside_down = error_text([&] { m.chain("shoulder_link", "wrist_1_link"); });
  EXPECT_TRUE(contains(upside_down, "not below")) << upside_down;
  EXPECT_TRUE(contains(upside_down, "shoulder_link")) << upside_down;
  EXPECT_TRUE(contains(upside_down, "wrist_1_link")) << upside_down;
  const std::string joint = error_text([&] { m.joint("elbow"); });
  EXPECT_TRUE(contains(joint, "elbow_joint")) << joint;  // lists the joints
  // A chain from a link to itself is empty but valid.
  const auto self = m.chain("tool0", "tool0");
  EXPECT_EQ(self.dof(), 0);
  EXPECT_TRUE(self.forward(Eigen::VectorXd()).isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_TRUE(self.inverse(Eigen::Isometry3d::Identity()).converged);
  Eigen::Isometry3d off = Eigen::Isometry3d::Identity();
  off.translation().z() = 0.1;
  EXPECT_FALSE(self.inverse(off).converged);
}

TEST(kinematics_model, ParsesGripper) {
  const auto m = vtla::RobotModel::from_file(kRobots + "parallel_gripper.urdf");
  EXPECT_EQ(m.root_link(), "gripper_base_link");
  EXPECT_EQ(count_pads(m), 2);
  EXPECT_TRUE(m.has_link("left_pad") && m.has_link("right_pad") && m.has_link("tcp"));
  EXPECT_EQ(count_movable(m), 2);
  const auto& left = m.joint("left_finger_joint");
  const auto& right = m.joint("right_finger_joint");
  EXPECT_EQ(left.type, vtla::JointType::Prismatic);
  EXPECT_DOUBLE_EQ(left.lower, 0.0);
  EXPECT_DOUBLE_EQ(left.upper, 0.0425);
  EXPECT_EQ(right.mimic_joint, "left_finger_joint");
  EXPECT_DOUBLE_EQ(right.mimic_multiplier, 1.0);

  // Pads touch when closed; fully open they are 85 mm apart, and the TCP lies midway.
  const auto lp = m.chain("left_pad"), rp = m.chain("right_pad");
  ASSERT_EQ(lp.dof(), 1);
  Eigen::VectorXd q(1);
  for (double opening : {0.0, 0.085}) {
    q << opening / 2;
    const Eigen::Isometry3d L = lp.forward(q), R = rp.forward(q);
    EXPECT_NEAR((L.translation() - R.translation()).norm(), opening, 1e-12);
    // Pad normals (z) face each other.
    EXPECT_NEAR(L.linear().col(2).dot(Eigen::Vector3d::UnitY()), -1.0, 1e-12);
    EXPECT_NEAR(R.linear().col(2).dot(Eigen::Vector3d::UnitY()), 1.0, 1e-12);
    const Eigen::Vector3d tcp = m.chain("tcp").forward(Eigen::VectorXd()).translation();
    EXPECT_TRUE(tcp.isApprox((L.translation() + R.translation()) / 2, 1e-12));
  }
}

TEST(kinematics_model, ParsesHand) {
  const auto m = vtla::RobotModel::from_file(kRobots + "dexterous_hand.urdf");
  EXPECT_EQ(m.root_link(), "hand_base_link");
  EXPECT_EQ(count_movable(m), 16);
  EXPECT_EQ(count_pads(m), 11);
  std::vector<std::string> movable;
  for (const auto& j : m.joints())
    if (j.type != vtla::JointType::Fixed) movable.push_back(j.name);
  std::vector<std::string> expected;
  for (const char* f : {"index", "middle", "ring", "thumb"})
    for (int k = 0; k < 4; ++k) expected.push_back(std::string(f) + "_joint_" + std::to_string(k));
  EXPECT_EQ(movable, expected);  // the documented order of the 16 hand joints
  for (const char* f : {"index", "middle", "ring", "thumb"}) {
    const auto c = m.chain(std::string(f) + "_tip");
    EXPECT_EQ(c.dof(), 4) << f;
    for (const auto& j : c.joints()) EXPECT_TRUE(j.has_limits && j.lower < j.upper) << j.name;
    EXPECT_TRUE(m.has_link(std::string(f) + "_tip_pad"));
    EXPECT_TRUE(m.has_link(std::string(f) + "_proximal_pad"));
  }
  EXPECT_TRUE(m.has_link("palm_center"));
  for (const char* p : {"palm_upper_pad", "palm_mid_pad", "palm_lower_pad"}) EXPECT_TRUE(m.has_link(p)) << p;
  // Flexing the index finger curls the tip toward the palm side (+x).
  const auto c = m.chain("index_tip");
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  const double x0 = c.forward(q).translation().x();
  q << 0.0, 0.8, 0.8, 0.8;
  EXPECT_GT(c.forward(q).translation().x(), x0 + 0.05);
}

TEST(kinematics_model, ParsesCombinedModels) {
  const auto g = vtla::RobotModel::from_file(kRobots + "ur5_gripper.urdf");
  EXPECT_EQ(g.root_link(), "base_link");
  EXPECT_EQ(count_movable(g), 8);
  EXPECT_EQ(count_pads(g), 2);
  const auto arm = ur5().chain("tool0");
  const auto tcp = g.chain("tcp");
  ASSERT_EQ(tcp.dof(), 6);
  std::mt19937_64 rng(6);
  for (int k = 0; k < 10; ++k) {
    const Eigen::VectorXd q = random_within(arm, rng);
    const Eigen::Isometry3d expected = arm.forward(q) * Eigen::Translation3d(0, 0, 0.125);
    EXPECT_TRUE(tcp.forward(q).isApprox(expected, 1e-12));
  }
  // IK to the gripper TCP on the combined model.
  Eigen::VectorXd q(6);
  q << 0.5, -1.0, 1.2, -1.7, -1.57, 0.3;
  const auto r = tcp.inverse(tcp.forward(q));
  EXPECT_TRUE(r.converged) << r.message;

  const auto h = vtla::RobotModel::from_file(kRobots + "ur5_hand.urdf");
  EXPECT_EQ(count_movable(h), 22);
  EXPECT_EQ(count_pads(h), 11);
  EXPECT_EQ(h.chain("palm_center").dof(), 6);
  EXPECT_EQ(h.chain("thumb_tip_pad").dof(), 10);
  EXPECT_EQ(h.chain("thumb_tip", "hand_base_link").dof(), 4);
}

TEST(kinematics_model, ParseErrors) {
  const std::string malformed = error_text([] { vtla::RobotModel::from_string("<robot name='x'><link name='a'>", "bad.urdf"); });
  EXPECT_TRUE(contains(malformed, "bad.urdf")) << malformed;
  EXPECT_THROW(vtla::RobotModel::from_string("this is not xml"), vtla::Error);
  EXPECT_THROW(vtla::RobotModel::from_string(""), vtla::Error);
  EXPECT_THROW(vtla::RobotModel::from_string("<robot name='r'><link name='a'/><link name='b'/></robot>"),
               vtla::Error);  // two roots
  EXPECT_THROW(vtla::RobotModel::from_string(R"(<robot name="r"><link name="a"/><link name="b"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/></joint></robot>)"),
               vtla::Error);  // revolute without <limit>
  EXPECT_THROW(vtla::RobotModel::from_string(R"(<robot name="r"><link name="a"/><link name="b"/>
      <joint name="j" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/>
      <limit lower="1" upper="-1" effort="1" velocity="1"/></joint></robot>)"),
               vtla::Error);  // inverted limits
  const std::string missing = error_text([] { vtla::RobotModel::from_file("/nonexistent/robot.urdf"); });
  EXPECT_TRUE(contains(missing, "/nonexistent/robot.urdf")) << missing;
  // A floating joint parses but cannot be part of a chain.
  const auto m = vtla::RobotModel::from_string(R"(<robot name="r"><link name="a"/><link name="b"/>
      <joint name="free" type="floating"><parent link="a"/><child link="b"/></joint></robot>)");
  const std::string floating = error_text([&] { m.chain("b"); });
  EXPECT_TRUE(contains(floating, "floating")) << floating;
}

// A link that is its own ancestor gets a parent from urdfdom, so it is no second root; the walk
// from the root never reaches it. Refused, naming it (the fuzz regression joint_cycle_*.urdf).
TEST(kinematics_model, JointCycleIsRefusedNamingTheLinks) {
  const std::string self = error_text([] {
    vtla::RobotModel::from_string(R"(<robot name="r"><link name="base"/><link name="a"/><link name="b"/>
      <joint name="j0" type="fixed"><parent link="base"/><child link="a"/></joint>
      <joint name="j1" type="fixed"><parent link="b"/><child link="b"/></joint></robot>)", "cycle.urdf");
  });
  EXPECT_TRUE(contains(self, "cycle.urdf") && contains(self, "link 'b' is not connected to the root link 'base'")) << self;
  const std::string pair = error_text([] {
    vtla::RobotModel::from_string(R"(<robot name="r"><link name="base"/><link name="a"/><link name="b"/><link name="c"/>
      <joint name="j0" type="fixed"><parent link="base"/><child link="a"/></joint>
      <joint name="j1" type="fixed"><parent link="b"/><child link="c"/></joint>
      <joint name="j2" type="fixed"><parent link="c"/><child link="b"/></joint></robot>)");
  });
  EXPECT_TRUE(contains(pair, "unreachable links: b, c")) << pair;
}

}  // namespace
