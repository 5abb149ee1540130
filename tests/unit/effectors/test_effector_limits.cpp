// Limits hold for any action. A seeded property test pushes random and adversarial action chunks
// through both arm effectors' decode (chunk_start and previous, with and without IK, decode_poses):
// huge values up to DBL_MAX, NaN/Inf in every dimension, denormals, 6D parts that are no rotation
// (zero, parallel, tiny or huge columns), steps that accumulate out of the workspace, gripper and
// hand targets past the URDF limits. Every command must pass command_violations()
// (tests/support/command_limits.hpp), or the decode must refuse the chunk with an Error naming the
// step and the dimension that an independent oracle (long double arithmetic) expects. A short table
// of the counts is printed.
//
// The ctest run pushes 2 x 10^5 actions (~3.5 s). The full campaign of 10^6 (~17 s on 2 cores):
//   VTLA_ACTION_LIMITS_N=1000000 build/bin/test_effectors_limits --gtest_filter='ActionLimits.Any*'
// VTLA_ACTION_LIMITS_N sets any count (lower under a sanitizer), VTLA_ACTION_LIMITS_SEED the seed.
// Also here: the default workspace is reachable, and a command whose IK failed reports where its
// joints really put the tool.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "command_limits.hpp"
#include "effector_registry.hpp"
#include "vtla/core/config.hpp"
#include "vtla/core/end_effector.hpp"
#include "vtla/core/error.hpp"
#include "vtla/core/registry.hpp"
#include "vtla/core/rotation6d.hpp"

namespace {

using vtla::EffectorCommand;
using vtla::EndEffector;
using vtla::RobotState;
using vtla::test::CommandLimits;

constexpr long kDefaultActions = 200000;  // ~3.5 s; 10^6 take ~17 s on the 2-core machine
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMax = std::numeric_limits<double>::max();
constexpr double kDenorm = std::numeric_limits<double>::denorm_min();
constexpr double kTiny = std::numeric_limits<double>::min();
constexpr double kSixDEps = 1e-6;  // rotation_from_6d's default eps, the threshold the oracle mirrors

vtla::PluginRegistry& registry() { return effector_registry(); }

std::shared_ptr<EndEffector> make(const std::string& yaml) {
  return registry().create_end_effector(vtla::parse_yaml(yaml, "limits_test.yaml"), {});
}

long env_long(const char* name, long fallback) {
  const char* v = std::getenv(name);
  return v && *v ? std::strtol(v, nullptr, 10) : fallback;
}

// The UR5 with the flange pointing straight down (the DH "tool down" pose), facing +x.
Eigen::VectorXd tool_down_q() {
  Eigen::VectorXd q(6);
  q << 0.0, -M_PI / 2, M_PI / 2, -M_PI / 2, -M_PI / 2, 0.0;
  return q;
}

// Tool-down orientation of `ee`'s TCP, turned by `yaw` about the root z axis.
Eigen::Matrix3d tool_down(const EndEffector& ee, double yaw) {
  return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * ee.arm_chain().forward(tool_down_q()).linear();
}

// Reachability of one point tool-down (any IK branch: 32 random restarts).
bool reachable_tool_down(const EndEffector& ee, const Eigen::Vector3d& p, double yaw, Eigen::VectorXd* q = nullptr) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = tool_down(ee, yaw);
  T.translation() = p;
  vtla::IkOptions o;
  o.restarts = 32;
  const vtla::IkResult r = ee.arm_chain().inverse(T, tool_down_q(), o);
  if (q) *q = r.q;
  return r.converged;
}

// ---------------------------------------------------------------------------------------------
// Chunk generators

enum Kind { kInBounds, kActionSpace, kHuge, kNonFinite, kDenormal, kBadRotation, kDrift, kTailPastLimits, kMixed, kKinds };
const char* const kKindNames[kKinds] = {"in bounds",  "action-space box", "huge values",       "NaN / Inf", "denormals",
                                        "bad 6D",     "drift out",        "tail past limits",  "mixed"};

struct Gen {
  std::mt19937_64 rng;
  explicit Gen(uint64_t seed) : rng(seed) {}
  double u(double lo = 0.0, double hi = 1.0) { return std::uniform_real_distribution<double>(lo, hi)(rng); }
  double n() { return std::normal_distribution<double>(0.0, 1.0)(rng); }
  int i(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); }  // inclusive
  bool p(double prob) { return u() < prob; }
  double one_of(std::initializer_list<double> v) { return *(v.begin() + i(0, static_cast<int>(v.size()) - 1)); }

  Eigen::Matrix3d rotation() {
    return Eigen::Quaterniond(n(), n(), n(), n()).normalized().toRotationMatrix();
  }
  Eigen::Matrix<double, 6, 1> six_d_of(const Eigen::Matrix3d& R) { return vtla::rotation_to_6d(R); }
  double huge() {
    return (p(0.5) ? 1.0 : -1.0) * one_of({1e10, 1e30, 1e100, 1e300, kMax});
  }
  double denormal() {
    return (p(0.5) ? 1.0 : -1.0) * one_of({kDenorm, 1e-310, 1e-320, kTiny, 0.0});
  }
  double non_finite() {
    return one_of({kNaN, kInf, -kInf});
  }
  double any() {  // the union of every value class
    const double r = u();
    if (r < 0.45) return 3.0 * n();
    if (r < 0.70) return huge();
    if (r < 0.95) return denormal();
    return non_finite();
  }

  // One of the degenerate (or legal but extreme) 6D parts.
  Eigen::Matrix<double, 6, 1> bad_six_d() {
    Eigen::Matrix<double, 6, 1> v = six_d_of(rotation());
    const Eigen::Vector3d a1 = v.head<3>();
    switch (i(0, 10)) {
      case 0: v.head<3>().setZero(); break;                                    // zero first column
      case 1: v.tail<3>().setZero(); break;                                    // zero second column
      case 2: v.tail<3>() = a1 * one_of({1.0, -3.0, 1e30, -1e-30, 1e300}); break;  // parallel
      case 3: v.tail<3>() = a1 + 1e-12 * Eigen::Vector3d(n(), n(), n()); break;  // nearly parallel
      case 4: v.head<3>() *= 1e-300; break;                                    // first column too short
      case 5: v.tail<3>() *= 1e-300; break;                                    // second column too short
      case 6: v *= one_of({1e30, 1e200, 1e300}); break;          // huge, but a rotation
      case 7: v.head<3>() *= 1e-5, v.tail<3>() *= 1e5; break;                  // mixed scales, a rotation
      case 8: v.head<3>().setConstant(kMax), v.tail<3>() << kMax, -kMax, 0.0; break;  // entries at DBL_MAX
      case 9: for (int k = 0; k < 6; ++k) v[k] = denormal(); break;            // all denormal
      default: v.segment<3>(3 * i(0, 1)).setConstant(non_finite()); break;    // a NaN/Inf column
    }
    return v;
  }
};

struct DecodeRig {
  std::string name;
  std::shared_ptr<EndEffector> ee;
  bool ik = true;          // decode() with solve_ik on
  bool poses_only = false; // decode_poses()
  bool chunk_start = true;
  CommandLimits limits;
  std::vector<RobotState> starts;  // measured states inside the limits and the box
};

// Start states: IK solutions tool-down at random points of the box, plus random joint vectors
// whose TCP lies in the box (odd orientations); fingers anywhere within their limits.
std::vector<RobotState> start_states(const EndEffector& ee, const CommandLimits& l, Gen& g) {
  std::vector<RobotState> out;
  const auto names = ee.effector_joint_names();
  auto fingers = [&] {
    Eigen::VectorXd e(static_cast<Eigen::Index>(names.size()));
    for (size_t k = 0; k < names.size(); ++k) {
      const auto& j = ee.model().joint(names[k]);
      e[static_cast<Eigen::Index>(k)] = g.u(j.lower, j.upper);
    }
    return e;
  };
  for (int tries = 0; out.size() < 24 && tries < 500; ++tries) {
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) p[a] = g.u(l.workspace_min[a], l.workspace_max[a]);
    Eigen::VectorXd q;
    if (reachable_tool_down(ee, p, g.u(-M_PI, M_PI), &q)) out.push_back({q, fingers()});
  }
  const auto& chain = ee.arm_chain();
  for (int tries = 0; out.size() < 40 && tries < 200000; ++tries) {
    Eigen::VectorXd q(chain.dof());
    for (int a = 0; a < chain.dof(); ++a) q[a] = g.u(chain.joints()[static_cast<size_t>(a)].lower, chain.joints()[static_cast<size_t>(a)].upper);
    const Eigen::Vector3d p = chain.forward(q).translation();
    if ((p.array() >= l.workspace_min.array()).all() && (p.array() <= l.workspace_max.array()).all()) out.push_back({q, fingers()});
  }
  return out;
}

Eigen::MatrixXd make_chunk(Kind kind, const EndEffector& ee, int H, Gen& g) {
  const vtla::ActionSpace& as = ee.action_space();
  const int A = as.dim;
  Eigen::MatrixXd c(H, A);
  auto tail_in_bounds = [&](int k) {
    for (int d = 9; d < A; ++d) c(k, d) = g.u(as.low[d], as.high[d]);
  };
  auto in_bounds = [&](int k) {
    for (int d = 0; d < 3; ++d) c(k, d) = g.u(-0.1, 0.1);
    c.row(k).segment<6>(3) = g.six_d_of(g.rotation()).transpose();
    tail_in_bounds(k);
  };
  for (int k = 0; k < H; ++k) in_bounds(k);
  switch (kind) {
    case kInBounds: break;
    case kActionSpace:
      for (int k = 0; k < H; ++k) {
        for (int d = 0; d < 3; ++d) c(k, d) = g.u(as.low[d], as.high[d]);
        const double scale = std::pow(10.0, g.u(-3, 3));
        for (int d = 3; d < 9; ++d) c(k, d) = scale * g.n();
        for (int d = 9; d < A; ++d) {
          const double span = as.high[d] - as.low[d];
          c(k, d) = g.u(as.low[d] - span, as.high[d] + span);
        }
      }
      break;
    case kHuge:
      for (int k = 0; k < H; ++k)
        for (int d = 0; d < A; ++d)
          if (g.p(0.3)) c(k, d) = g.huge();
      break;
    case kNonFinite:
      for (int m = g.i(1, 3); m > 0; --m) c(g.i(0, H - 1), g.i(0, A - 1)) = g.non_finite();
      break;
    case kDenormal:
      for (int k = 0; k < H; ++k)
        for (int d = 0; d < A; ++d)
          if (g.p(0.5)) c(k, d) = g.denormal();
      break;
    case kBadRotation:
      for (int k = 0; k < H; ++k)
        if (g.p(0.7)) c.row(k).segment<6>(3) = g.bad_six_d().transpose();
      break;
    case kDrift: {
      // One direction, growing steps: with `previous` the steps add up; with `chunk_start` the k-th
      // offset is (k+1) steps, as a policy walking away would predict it.
      Eigen::Vector3d dir(g.n(), g.n(), g.n());
      dir.normalize();
      const double step = g.u(0.02, 0.5);
      const Eigen::Matrix3d turn = Eigen::AngleAxisd(g.u(0.05, 0.6), Eigen::Vector3d(g.n(), g.n(), g.n()).normalized()).toRotationMatrix();
      Eigen::Matrix3d R = turn;
      for (int k = 0; k < H; ++k) {
        c.row(k).head<3>() = (step * (g.p(0.5) ? 1.0 : k + 1.0) * dir).transpose();
        c.row(k).segment<6>(3) = g.six_d_of(g.p(0.5) ? turn : R).transpose();
        R = turn * R;
      }
      break;
    }
    case kTailPastLimits:
      for (int k = 0; k < H; ++k)
        for (int d = 9; d < A; ++d) {
          const double by = g.one_of({1e-9, 0.01, 1.0, 1e3, 1e30, kMax});
          c(k, d) = g.p(0.5) ? as.low[d] - by : as.high[d] + by;
        }
      break;
    case kMixed:
      for (int k = 0; k < H; ++k)
        for (int d = 0; d < A; ++d)
          if (g.p(0.5)) c(k, d) = g.any();
      break;
    default: break;
  }
  return c;
}

// ---------------------------------------------------------------------------------------------
// The oracle: what decode must do with a chunk, computed independently in long double.

struct Expected {
  bool refuse = false;
  bool ambiguous = false;  // a 6D part within 1 % of the degeneracy threshold: either outcome is right
  int step = -1;
  std::string needle;  // what the error must say about the dimension
};

Expected expected_outcome(const Eigen::MatrixXd& a, const std::vector<std::string>& names) {
  Expected e;
  for (Eigen::Index k = 0; k < a.rows() && !e.refuse; ++k)
    for (Eigen::Index d = 0; d < a.cols(); ++d)
      if (!std::isfinite(a(k, d))) {
        e.refuse = true;
        e.step = static_cast<int>(k);
        e.needle = "dimension '" + names[static_cast<size_t>(d)] + "' (column " + std::to_string(d) + ")";
        break;
      }
  if (e.refuse) return e;
  for (Eigen::Index k = 0; k < a.rows(); ++k) {
    long double a1[3], a2[3];
    for (int i = 0; i < 3; ++i) a1[i] = a(k, 3 + i), a2[i] = a(k, 6 + i);
    const long double n1 = std::sqrt(a1[0] * a1[0] + a1[1] * a1[1] + a1[2] * a1[2]);
    const long double m2 = std::sqrt(a2[0] * a2[0] + a2[1] * a2[1] + a2[2] * a2[2]);
    const long double cx = a1[1] * a2[2] - a1[2] * a2[1], cy = a1[2] * a2[0] - a1[0] * a2[2], cz = a1[0] * a2[1] - a1[1] * a2[0];
    auto near = [](long double x, long double thr) { return x > 0.99L * thr && x < 1.01L * thr; };
    if (n1 < kSixDEps || near(n1, kSixDEps)) {
      e.refuse = true, e.ambiguous = near(n1, kSixDEps), e.step = static_cast<int>(k), e.needle = "r6d_0..r6d_2";
      return e;
    }
    const long double orth = std::sqrt(cx * cx + cy * cy + cz * cz) / n1;  // |a2| sin(angle)
    const long double thr = kSixDEps * std::max<long double>(1.0L, m2);
    if (orth < thr || near(orth, thr)) {
      e.refuse = true, e.ambiguous = near(orth, thr), e.step = static_cast<int>(k), e.needle = "r6d_3..r6d_5";
      return e;
    }
  }
  return e;
}

// ---------------------------------------------------------------------------------------------

struct Counts {
  long chunks = 0, actions = 0, commands = 0, refusals = 0, ik_failed = 0, clamped = 0, violations = 0, ambiguous = 0;
  double decode_s = 0.0;
  void add(const Counts& o) {
    chunks += o.chunks, actions += o.actions, commands += o.commands, refusals += o.refusals, ik_failed += o.ik_failed;
    clamped += o.clamped, violations += o.violations, ambiguous += o.ambiguous, decode_s += o.decode_s;
  }
};

std::vector<DecodeRig> decode_rigs(Gen& g) {
  const std::string grip = "type: end_effector.parallel_gripper\n", hand = "type: end_effector.dexterous_hand\n";
  const std::string task_box = "workspace_min: [0.1, -0.5, 0.02]\nworkspace_max: [0.8, 0.5, 0.6]\n";
  const std::string prev = "relative_to: previous\n", no_ik = "solve_ik: false\n";
  std::vector<DecodeRig> s = {
      {"gripper, chunk_start, IK", make(grip), true, false, true},
      {"gripper, previous, IK", make(grip + prev), true, false, false},
      {"gripper, previous, task box, IK", make(grip + prev + task_box), true, false, false},
      {"gripper, previous, no IK", make(grip + prev + no_ik), false, false, false},
      {"gripper, decode_poses", make(grip), false, true, true},
      {"hand, chunk_start, IK", make(hand), true, false, true},
      {"hand, previous, IK", make(hand + prev), true, false, false},
      {"hand, chunk_start, no IK", make(hand + no_ik), false, false, true},
  };
  for (DecodeRig& x : s) {
    x.limits = CommandLimits::of(*x.ee);
    x.starts = start_states(*x.ee, x.limits, g);
  }
  return s;
}

// Decodes one chunk and checks the outcome; returns the violations (and counts into `c`).
std::vector<std::string> run_chunk(const DecodeRig& s, const Eigen::MatrixXd& chunk, const RobotState& start, Counts& c) {
  std::vector<std::string> bad;
  const Expected want = expected_outcome(chunk, s.ee->action_space().names);
  ++c.chunks;
  c.actions += chunk.rows();
  c.ambiguous += want.ambiguous;
  std::vector<EffectorCommand> cmds;
  std::string error;
  const auto t0 = std::chrono::steady_clock::now();
  try {
    cmds = s.poses_only ? s.ee->decode_poses(chunk, start) : s.ee->decode(chunk, start);
  } catch (const vtla::Error& e) {
    error = e.what();
  } catch (const std::exception& e) {
    bad.push_back(std::string("not a vtla::Error: ") + e.what());
    return bad;
  }
  c.decode_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!error.empty()) {
    ++c.refusals;
    if (!want.refuse) {
      bad.push_back("refused a chunk the oracle accepts: " + error);
    } else if (!want.ambiguous) {
      const std::string step = "action step " + std::to_string(want.step);
      if (error.find(step + ",") == std::string::npos && error.find(step + " (") == std::string::npos)
        bad.push_back("the error does not name " + step + ": " + error);
      if (error.find(want.needle) == std::string::npos) bad.push_back("the error does not name " + want.needle + ": " + error);
      if (error.find(s.ee->action_space().names.size() == 10 ? "parallel_gripper" : "dexterous_hand") == std::string::npos)
        bad.push_back("the error does not name the effector: " + error);
    }
    return bad;
  }
  if (want.refuse && !want.ambiguous) bad.push_back("accepted a chunk the oracle refuses at step " + std::to_string(want.step) + " (" + want.needle + ")");
  if (static_cast<Eigen::Index>(cmds.size()) != chunk.rows())
    bad.push_back(std::to_string(cmds.size()) + " commands for " + std::to_string(chunk.rows()) + " steps");
  const vtla::ActionSpace& as = s.ee->action_space();
  const Eigen::Vector3d p0 = s.ee->tool_pose(start).translation();
  for (size_t k = 0; k < cmds.size(); ++k) {
    const EffectorCommand& cmd = cmds[k];
    ++c.commands;
    c.clamped += cmd.clamped;
    if (s.ik) c.ik_failed += !cmd.ik_converged;
    for (const std::string& v : vtla::test::command_violations(*s.ee, cmd, s.limits, s.ik))
      bad.push_back("step " + std::to_string(k) + ": " + v);
    // The clamp flag: a tail value outside its bounds, or (chunk_start) a position outside the box.
    bool outside = false;
    for (int d = 9; d < as.dim; ++d) outside = outside || chunk(static_cast<Eigen::Index>(k), d) < as.low[d] || chunk(static_cast<Eigen::Index>(k), d) > as.high[d];
    if (s.chunk_start) {
      const Eigen::Vector3d raw = p0 + chunk.row(static_cast<Eigen::Index>(k)).head<3>().transpose();
      outside = outside || (raw.array() < s.limits.workspace_min.array()).any() || (raw.array() > s.limits.workspace_max.array()).any();
    }
    if (outside && !cmd.clamped) bad.push_back("step " + std::to_string(k) + ": a value outside its bounds but clamped = false");
  }
  return bad;
}

TEST(ActionLimits, AnyActionDecodesInsideTheLimitsOrIsRefused) {
  const long target = env_long("VTLA_ACTION_LIMITS_N", kDefaultActions);
  const uint64_t seed = static_cast<uint64_t>(env_long("VTLA_ACTION_LIMITS_SEED", 15));
  ASSERT_GT(target, 0);
  Gen g(seed);
  const std::vector<DecodeRig> all = decode_rigs(g);
  for (const DecodeRig& s : all) ASSERT_GE(s.starts.size(), 30u) << s.name << ": too few start states";

  std::vector<Counts> by_setup(all.size());
  std::vector<Counts> by_kind(kKinds);
  std::vector<std::string> examples;
  long actions = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (long n = 0; actions < target; ++n) {
    const size_t si = static_cast<size_t>(n % static_cast<long>(all.size()));
    const DecodeRig& s = all[si];
    const Kind kind = static_cast<Kind>(g.i(0, kKinds - 1));
    const int H = g.i(1, 16);
    const Eigen::MatrixXd chunk = make_chunk(kind, *s.ee, H, g);
    const RobotState& start = s.starts[static_cast<size_t>(g.i(0, static_cast<int>(s.starts.size()) - 1))];
    Counts c;
    const std::vector<std::string> bad = run_chunk(s, chunk, start, c);
    c.violations = static_cast<long>(bad.size());
    by_setup[si].add(c);
    by_kind[kind].add(c);
    actions += H;
    for (const std::string& b : bad)
      if (examples.size() < 20) examples.push_back(s.name + " / " + kKindNames[kind] + ": " + b);
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  Counts total;
  std::printf("\naction limits, seed %llu: %ld actions in %.1f s\n", static_cast<unsigned long long>(seed), actions, wall);
  std::printf("| setup | chunks | actions | commands checked | refusals | IK failed | clamped | violations | decode us/action |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|\n");
  for (size_t i = 0; i < all.size(); ++i) {
    const Counts& c = by_setup[i];
    total.add(c);
    std::printf("| %s | %ld | %ld | %ld | %ld | %ld | %ld | %ld | %.1f |\n", all[i].name.c_str(), c.chunks, c.actions, c.commands,
                c.refusals, c.ik_failed, c.clamped, c.violations, 1e6 * c.decode_s / std::max(1L, c.actions));
  }
  std::printf("| **all** | %ld | %ld | %ld | %ld | %ld | %ld | %ld | %.1f |\n", total.chunks, total.actions, total.commands,
              total.refusals, total.ik_failed, total.clamped, total.violations, 1e6 * total.decode_s / std::max(1L, total.actions));
  std::printf("\n| chunk kind | chunks | actions | commands checked | refusals | violations |\n|---|---|---|---|---|---|\n");
  for (int k = 0; k < kKinds; ++k)
    std::printf("| %s | %ld | %ld | %ld | %ld | %ld |\n", kKindNames[k], by_kind[k].chunks, by_kind[k].actions, by_kind[k].commands,
                by_kind[k].refusals, by_kind[k].violations);
  std::printf("(%ld chunks within 1%% of the 6D degeneracy threshold, either outcome accepted)\n", total.ambiguous);
  for (const std::string& e : examples) ADD_FAILURE() << e;
  EXPECT_EQ(total.violations, 0);
  EXPECT_EQ(total.actions, actions);
  // Every class of chunk was exercised, and both outcomes occurred.
  for (int k = 0; k < kKinds; ++k) EXPECT_GT(by_kind[k].chunks, 0) << kKindNames[k];
  EXPECT_GT(total.refusals, 0);
  EXPECT_GT(total.commands, total.actions / 4);
  EXPECT_GT(total.ik_failed, 0);  // the drift chunks leave the arm's reach
}

// ---------------------------------------------------------------------------------------------
// Reachability of the default workspace

TEST(ActionLimits, DefaultWorkspaceIsReachableToolDown) {
  for (const char* type : {"end_effector.parallel_gripper", "end_effector.dexterous_hand"}) {
    auto ee = make(std::string("type: ") + type + "\n");
    const CommandLimits l = CommandLimits::of(*ee);
    // A 9 x 9 x 9 grid over the box (corners, edges and faces included) plus random points, each
    // at a random yaw.
    Gen g(3);
    int points = 0, failed = 0;
    std::string first;
    const int n = 9;
    auto check = [&](const Eigen::Vector3d& p) {
      ++points;
      if (!reachable_tool_down(*ee, p, g.u(-M_PI, M_PI))) {
        if (!failed++) first = "(" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")";
      }
    };
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          check(l.workspace_min + (l.workspace_max - l.workspace_min).cwiseProduct(Eigen::Vector3d(i, j, k) / (n - 1)));
    for (int r = 0; r < 200; ++r)
      check(Eigen::Vector3d(g.u(l.workspace_min.x(), l.workspace_max.x()), g.u(l.workspace_min.y(), l.workspace_max.y()),
                            g.u(l.workspace_min.z(), l.workspace_max.z())));
    std::printf("%s: default workspace [%g, %g, %g]..[%g, %g, %g]: %d of %d points reachable tool-down\n", type,
                l.workspace_min.x(), l.workspace_min.y(), l.workspace_min.z(), l.workspace_max.x(), l.workspace_max.y(),
                l.workspace_max.z(), points - failed, points);
    EXPECT_EQ(failed, 0) << type << ": first unreachable point " << first;
  }
}

// ---------------------------------------------------------------------------------------------
// tool_pose and arm_q agree when IK fails

TEST(ActionLimits, UnreachableTargetReportsWhereTheJointsPutTheTool) {
  // The old default box reaches 1.34 m from the base at its corners, out of the UR5's reach: a step
  // clamped to (-0.95, -0.95, 0) cannot be solved.
  auto ee = make("type: end_effector.parallel_gripper\nworkspace_min: [-0.95, -0.95, 0.0]\nworkspace_max: [0.95, 0.95, 1.1]\n");
  RobotState s;
  s.arm_q = tool_down_q();
  s.effector_q = Eigen::Vector2d(0.01, 0.01);
  Eigen::MatrixXd chunk(2, 10);
  chunk.row(0) << -5, -5, -5, 1, 0, 0, 0, 1, 0, 0.04;     // clamped to the corner, unreachable
  chunk.row(1) << 0.01, 0, 0, 1, 0, 0, 0, 1, 0, 0.04;     // 1 cm from the start: reachable
  const auto cmds = ee->decode(chunk, s);
  const EffectorCommand& far = cmds[0];
  EXPECT_TRUE(far.clamped);
  EXPECT_FALSE(far.ik_converged);
  EXPECT_LT((far.target_pose.translation() - Eigen::Vector3d(-0.95, -0.95, 0.0)).norm(), 1e-12);
  // tool_pose is FK of the commanded joints, not the target, and the gap is reported.
  const Eigen::Isometry3d fk = ee->arm_chain().forward(far.arm_q);
  EXPECT_LT((far.tool_pose.matrix() - fk.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_GT(far.ik_position_error, 0.3);
  EXPECT_NEAR(far.ik_position_error, (fk.translation() - far.target_pose.translation()).norm(), 1e-12);
  EXPECT_TRUE(ee->arm_chain().within_limits(far.arm_q));
  EXPECT_TRUE((far.tool_pose.translation().array() >= Eigen::Array3d(-0.95 - 1e-5, -0.95 - 1e-5, -1e-5)).all());
  // The next, reachable step is solved from the measured joints (the failed step moved no seed).
  EXPECT_TRUE(cmds[1].ik_converged);
  EXPECT_EQ(cmds[1].tool_pose.matrix(), cmds[1].target_pose.matrix());
  EXPECT_LT(cmds[1].ik_position_error, 1e-5);
  const CommandLimits l = CommandLimits::of(*ee);
  for (const auto& c : cmds) EXPECT_TRUE(vtla::test::command_violations(*ee, c, l, true).empty());
  // decode_poses keeps the target: no joints, nothing to disagree with.
  const auto poses = ee->decode_poses(chunk, s);
  EXPECT_EQ(poses[0].tool_pose.matrix(), far.target_pose.matrix());
  EXPECT_EQ(poses[0].arm_q.size(), 0);
}

TEST(ActionLimits, BestEffortOutsideTheWorkspaceHoldsTheSeed) {
  // A small box around the start: an unreachable target clamped into it must not send the arm to a
  // best-effort configuration whose TCP is outside the box; the command holds the measured joints.
  auto probe = make("type: end_effector.parallel_gripper\n");
  RobotState s;
  s.arm_q = tool_down_q();
  s.arm_q[0] = 0.2;
  s.effector_q = Eigen::Vector2d(0.01, 0.01);
  const Eigen::Vector3d p0 = probe->tool_pose(s).translation();
  char box[256];
  std::snprintf(box, sizeof box, "workspace_min: [%.17g, %.17g, %.17g]\nworkspace_max: [%.17g, %.17g, %.17g]\n", p0.x() - 0.02,
                p0.y() - 0.02, p0.z() - 0.02, p0.x() + 0.02, p0.y() + 0.02, p0.z() + 0.02);
  auto ee = make(std::string("type: end_effector.parallel_gripper\nik_max_iterations: 3\n") + box);
  Eigen::MatrixXd chunk(1, 10);
  // A half turn about x: IK cannot get there in 3 iterations.
  chunk.row(0) << 0.02, 0.02, 0.02, 1, 0, 0, 0, -1, 0, 0.04;
  const EffectorCommand c = ee->decode(chunk, s).at(0);
  ASSERT_FALSE(c.ik_converged);
  // The solver's best effort (the effector's IK options) leaves the box ...
  vtla::IkOptions o;
  o.max_iterations = 3;
  o.restarts = 0;
  const vtla::IkResult r = ee->arm_chain().inverse(c.target_pose, s.arm_q, o);
  ASSERT_FALSE(r.converged);
  const CommandLimits l = CommandLimits::of(*ee);
  const Eigen::Vector3d best = ee->arm_chain().forward(r.q).translation();
  ASSERT_TRUE((best.array() < l.workspace_min.array() - 1e-5).any() || (best.array() > l.workspace_max.array() + 1e-5).any())
      << best.transpose();
  // ... so the command holds the measured joints, and reports that pose.
  EXPECT_EQ(c.arm_q, s.arm_q);
  EXPECT_LT((c.tool_pose.translation() - p0).norm(), 1e-12);
  const auto bad = vtla::test::command_violations(*ee, c, l, true);
  EXPECT_TRUE(bad.empty()) << bad.front();
}

TEST(ActionLimits, MeasuredJointsPastTheLimitsAreClampedBeforeTheyAreHeld) {
  // A measured state a little past a URDF limit (a simulator's overshoot): every command, a hold
  // included, is inside the limits.
  auto ee = make("type: end_effector.parallel_gripper\nworkspace_min: [-0.95, -0.95, 0.0]\nworkspace_max: [0.95, 0.95, 1.1]\n");
  RobotState s;
  s.arm_q = tool_down_q();
  s.arm_q[5] = 2 * M_PI + 0.01;  // wrist 3, past +2 pi
  s.effector_q = Eigen::Vector2d(0.01, 0.01);
  Eigen::MatrixXd chunk(1, 10);
  chunk.row(0) << -5, -5, -5, 1, 0, 0, 0, 1, 0, 0.04;  // unreachable: the command holds
  const EffectorCommand c = ee->decode(chunk, s).at(0);
  EXPECT_FALSE(c.ik_converged);
  EXPECT_TRUE(ee->arm_chain().within_limits(c.arm_q)) << c.arm_q.transpose();
}

TEST(ActionLimits, HugeSixDColumnsDecodeToAProperRotation) {
  // Columns of 1e200 and DBL_MAX used to overflow the norm and decode to a zero "rotation".
  auto ee = make("type: end_effector.parallel_gripper\nsolve_ik: false\n");
  RobotState s;
  s.arm_q = tool_down_q();
  s.effector_q = Eigen::Vector2d(0.01, 0.01);
  Eigen::MatrixXd chunk(3, 10);
  chunk.row(0) << 0, 0, 0, 1e200, 0, 0, 0, 1e200, 0, 0.04;
  chunk.row(1) << 0, 0, 0, kMax, kMax, 0, -kMax, kMax, 0, 0.04;
  chunk.row(2) << 0, 0, 0, 1e-5, 0, 0, 0, 1e5, 0, 0.04;
  const auto cmds = ee->decode(chunk, s);
  const Eigen::Matrix3d start = ee->tool_pose(s).linear();
  const Eigen::Matrix3d rz = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((cmds[0].tool_pose.linear() - start).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((cmds[1].tool_pose.linear() - rz * start).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((cmds[2].tool_pose.linear() - start).cwiseAbs().maxCoeff(), 1e-12);
  // A huge, exactly parallel pair is degenerate however large: refused, naming the step and columns.
  chunk.row(2) << 0, 0, 0, 1e300, 2e300, 0, 3e300, 6e300, 0, 0.04;
  std::string msg;
  try {
    ee->decode(chunk, s);
  } catch (const vtla::Error& e) {
    msg = e.what();
  }
  EXPECT_NE(msg.find("action step 2 (r6d_0..r6d_5)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("r6d_3..r6d_5"), std::string::npos) << msg;
}

}  // namespace
