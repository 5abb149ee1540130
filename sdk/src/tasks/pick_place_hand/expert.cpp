// The scripted side-grasp expert of pick_place_hand (docs/tasks.md, "pick_place_hand"): a phase
// machine over privileged poses. The palm approaches the bottle's side (flat on a box's face that
// looks toward the robot), the index, middle and ring fingers hook over and behind it, pressing it
// into the palm. With touch, each finger curls until its pads feel the grip target and stops
// there; a failed grasp (a finger curled through without touching, the bottle not rising with
// the hand, the pads losing it on the way) re-opens and retries with a 1.6x firmer grip. Without
// touch, the fingers curl to the angles at which their tips meet the seen far face, plus a fixed
// squeeze, and nothing is checked.
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "tasks/common/expert_motion.hpp"
#include "tasks/common/geometry.hpp"
#include "vtla/tasks/pick_place_hand.hpp"
#include "vtla/core/error.hpp"

namespace vtla::tasks {

namespace {

using detail::palm_facing;
using detail::uniform;

enum class Phase { Approach, Reach, Close, Lift, Transport, Lower, Release, Retreat, Hold, Reopen };
constexpr const char* kPhaseNames[] = {"approach", "reach",   "close",   "lift", "transport",
                                       "lower",    "release", "retreat", "hold", "reopen"};

constexpr int kCurling = 3;          // index, middle, ring hook the bottle; the thumb stays parked
constexpr double kContact = 0.3;     // N: a finger feels the bottle
constexpr double kWrap = 0.6;        // curl at which the proximal phalanx lies over the bottle
constexpr double kBackOff = 0.08;      // m: pre-grasp distance behind the bottle along the approach
constexpr double kFreeRate = 0.006;     // curl per step behind the bottle before touching it
constexpr double kCarryMargin = 1.4;  // touch: grip target x this for the carry
constexpr double kSlip = 0.004;        // m the bottle may slide in the hand before touch grips harder
constexpr double kBlindSqueeze = 0.025; // touch off: curl past the seen far face (~2.5 mm)
// Where the bottle sits in the hand frame (hand_base_link): its near face on the palm pads
// (x = 0.018) plus a small gap, its top side just under the curled proximal phalanges.
constexpr double kPalmFace = 0.018, kPalmGap = 0.002, kUnderFingers = 0.099;
const Eigen::Vector3d kPalmCenter(0.015, 0.0, 0.05);  // palm_center (the TCP) in the hand frame

// A finger's three flexion joints as a function of its curl c in [0, 1]: up to kWrap the
// proximal phalanx swings over the bottle's side, beyond it the middle and distal phalanges bend
// down behind the bottle until the fingertip pad faces the palm.
std::array<double, 3> curl_angles(double c) {
  const double s1 = std::min(c / kWrap, 1.0), s2 = std::max(0.0, (c - kWrap) / (1.0 - kWrap));
  return {1.50 * s1, 0.45 * s2, 0.5 * s1 + 1.1 * s2};
}

}  // namespace

struct HandExpert::Impl {
  ExpertOptions opt;
  std::mt19937_64 rng;
  detail::PhaseClock<Phase> clock{Phase::Approach, kPhaseNames};
  int retries = 0;
  // Seeded style of this demonstration.
  double speed = 0.2, squeeze_rate = 0.002, pause = 4, force = 1.5;
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // grasp point noise (hand frame)
  // The commanded target.
  detail::ToolTarget target;
  std::array<double, kCurling> curl{0, 0, 0};
  Eigen::VectorXd hand_q;  // 16 joint targets
  std::array<std::array<int, 4>, 4> slot{};  // [finger][joint] -> index in the hand's joints
  // Waypoints and measurements of the current attempt.
  Eigen::Vector3d approach, grasp_p;
  double seen_width = 0.05, planned_curl = 0.9, tcp_over_bottom = 0, lift_obj_z0 = 0, lift_tcp_z0 = 0;
  Eigen::Vector2d obj_in_tcp = Eigen::Vector2d::Zero();
  KinematicChain index_pad;  // hand_base_link -> index_tip_pad, for the touch-off plan

  bool move(const PickPlaceHandEnv& env) { return target.move(env.tcp_pose().translation(), env.dt(), speed, clock.timer); }

  // The palm's approach direction and the bottle's extents across (along the approach) and
  // along the fingers, from its current pose: a box is approached square to the face that looks
  // most toward the robot, a cylinder radially.
  void plan_grasp(const PickPlaceHandEnv& env) {
    const ObjectSpec& o = env.object();
    const Eigen::Isometry3d T = env.object_pose();
    const Eigen::Vector3d c = T.translation();
    Eigen::Vector3d a(c.x(), c.y(), 0.0);
    a.normalize();
    double across = o.size[0], along = o.size[1];
    if (o.shape == "box") {
      double best = -2;
      for (int k = 0; k < 2; ++k)
        for (double s : {-1.0, 1.0}) {
          Eigen::Vector3d n = s * T.linear().col(k);
          n.z() = 0;
          n.normalize();
          if (-n.dot(a) > best) {
            best = -n.dot(a);
            approach = -n;
            across = o.size[static_cast<size_t>(k)];
            along = o.size[static_cast<size_t>(1 - k)];
          }
        }
    } else {
      approach = a;
    }
    seen_width = across;
    const Eigen::Matrix3d R = palm_facing(std::atan2(approach.y(), approach.x()));
    target.goal_q = Eigen::Quaterniond(R);
    // The palm centre's height over the bottle's bottom: the middle finger near the bottle's
    // middle, the ring finger above the table and the index finger below the bottle's top.
    const double bottom = c.z() - o.size[2] / 2;
    const double h = std::clamp(o.size[2] / 2 + 0.01, 0.065, o.size[2] - 0.055);
    const Eigen::Vector3d in_hand(kPalmFace + kPalmGap + across / 2, 0.0, kUnderFingers - along / 2);
    grasp_p = Eigen::Vector3d(c.x(), c.y(), bottom + h) - R * (in_hand - kPalmCenter) + R * offset;
    target.goal = grasp_p - kBackOff * approach;
    // Touch off: the curl at which the fingertip pad reaches the seen far face.
    const double far = kPalmFace + kPalmGap + across;
    planned_curl = 1.0;
    for (double lo = kWrap, hi = 1.0, it = 0; it < 30; ++it) {
      const double mid = (lo + hi) / 2;
      (tip_x(mid) > far ? lo : hi) = mid;
      planned_curl = hi;
    }
  }

  // The index fingertip pad's x (toward the palm normal) in the hand frame at curl c.
  double tip_x(double c) const {
    const std::array<double, 3> a = curl_angles(c);
    Eigen::VectorXd qc(4);
    qc << 0.0, a[0], a[1], a[2];
    return index_pad.forward(qc).translation().x();
  }

  void apply_curl() {
    for (int f = 0; f < kCurling; ++f) {
      const std::array<double, 3> a = curl_angles(curl[static_cast<size_t>(f)]);
      for (int k = 0; k < 3; ++k) hand_q[slot[static_cast<size_t>(f)][static_cast<size_t>(k + 1)]] = a[static_cast<size_t>(k)];
    }
  }

  void new_offset() {
    offset = Eigen::Vector3d(uniform(rng, -0.001, 0.002), uniform(rng, -0.004, 0.004), uniform(rng, -0.002, 0.002));
  }
};

HandExpert::HandExpert(const PickPlaceHandEnv& env, ExpertOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.opt = options;
  I.rng.seed(options.seed ^ 0x9E3779B97F4A7C15ull);
  I.speed = uniform(I.rng, 0.15, 0.24);
  I.squeeze_rate = uniform(I.rng, 0.0015, 0.0025);
  I.pause = std::round(uniform(I.rng, 3, 8));
  I.force = uniform(I.rng, 0.8, 1.2);
  I.new_offset();
  const std::vector<std::string> joints = env.effector().effector_joint_names();
  const char* const fingers[4] = {"index", "middle", "ring", "thumb"};
  for (int f = 0; f < 4; ++f)
    for (int k = 0; k < 4; ++k) {
      const std::string name = std::string(fingers[f]) + "_joint_" + std::to_string(k);
      const auto it = std::find(joints.begin(), joints.end(), name);
      if (it == joints.end()) throw Error(env.task().source, "the hand expert needs a hand joint named '" + name + "'");
      I.slot[static_cast<size_t>(f)][static_cast<size_t>(k)] = static_cast<int>(it - joints.begin());
    }
  I.hand_q = env.open_hand();
  I.index_pad = env.effector().model().chain("index_tip_pad", "hand_base_link");
  I.target.start_at(env.tcp_pose());
  I.plan_grasp(env);
}

HandExpert::~HandExpert() = default;
int HandExpert::retries() const { return impl_->retries; }
std::string HandExpert::phase() const { return impl_->clock.name(); }

Eigen::VectorXd HandExpert::act(const PickPlaceHandEnv& env) {
  Impl& I = *impl_;
  const ObjectSpec& o = env.object();
  const std::array<double, PickPlaceHandEnv::kFingers> f = env.finger_forces();
  const double grip = f[0] + f[1] + f[2];
  I.clock.tick();
  auto retry = [&] {
    ++I.retries;
    I.force *= 1.6;
    I.clock.go(Phase::Reopen);
  };
  auto start_lift = [&] {
    I.lift_obj_z0 = env.object_pose().translation().z();
    I.lift_tcp_z0 = env.tcp_pose().translation().z();
    I.target.goal = I.target.p + Eigen::Vector3d(0, 0, 0.10);
    I.clock.go(Phase::Lift);
  };
  // How far the bottle has slid down in the hand since the lift check.
  auto slip = [&] {
    const double now = env.tcp_pose().translation().z() - (env.object_pose().translation().z() - o.size[2] / 2);
    return now - I.tcp_over_bottom;
  };
  auto open_step = [&](double rate) {
    bool open = true;
    for (double& c : I.curl) {
      c = std::max(0.0, c - rate);
      open = open && c <= 0.0;
    }
    return open;
  };
  // Touch keeps the grip while the bottle is carried: a finger whose pads feel less than the
  // target (the load shifting under acceleration) curls a little further.
  auto hold_grip = [&] {
    if (!I.opt.touch) return;
    for (int k = 0; k < kCurling; ++k)
      if (f[static_cast<size_t>(k)] < I.force) {
        double& c = I.curl[static_cast<size_t>(k)];
        c = std::min(1.0, c + I.squeeze_rate);
      }
  };
  if (I.clock.phase == Phase::Lift || I.clock.phase == Phase::Transport || I.clock.phase == Phase::Lower) hold_grip();
  switch (I.clock.phase) {
    case Phase::Approach:
      if (I.move(env)) {
        I.target.goal = I.grasp_p;
        I.clock.go(Phase::Reach);
      }
      break;
    case Phase::Reach:
      if (I.move(env) && I.clock.timer > I.pause) I.clock.go(Phase::Close);
      break;
    case Phase::Close:
      if (I.opt.touch) {
        // Each finger: wrap quickly, then curl slowly until its pads feel the grip target.
        bool all = true, missed = false;
        for (int k = 0; k < kCurling; ++k) {
          double& c = I.curl[static_cast<size_t>(k)];
          const bool felt = f[static_cast<size_t>(k)] >= I.force;
          // Fast while the finger swings free, slowly once its pads touch the bottle.
          const double rate = c < kWrap - 0.05 ? 0.02 : (f[static_cast<size_t>(k)] < kContact ? kFreeRate : I.squeeze_rate);
          if (!felt) c = std::min(1.0, c + rate);
          all = all && felt;
          missed = missed || (c >= 1.0 && f[static_cast<size_t>(k)] < kContact);
        }
        if (all && I.clock.timer > I.pause) start_lift();
        else if (missed && I.retries < I.opt.max_retries) retry();  // curled through without touching
        else if (missed || I.clock.timer > 300) start_lift();
      } else {
        const double target = std::min(1.0, I.planned_curl + kBlindSqueeze);
        bool there = true;
        for (double& c : I.curl) {
          c = std::min(target, c + (c < kWrap - 0.05 ? 0.02 : kFreeRate));
          there = there && c >= target;
        }
        if (there && I.clock.timer > 12 + I.pause) start_lift();
      }
      break;
    case Phase::Lift:
      if (I.move(env) && I.clock.timer > I.pause) {
        const double obj_rise = env.object_pose().translation().z() - I.lift_obj_z0;
        const double tcp_rise = env.tcp_pose().translation().z() - I.lift_tcp_z0;
        const bool held = grip >= 3 * kContact && obj_rise > 0.8 * tcp_rise;
        if (I.opt.touch && !held && I.retries < I.opt.max_retries) {
          retry();
          break;
        }
        const Eigen::Vector3d t = env.tcp_pose().translation(), c = env.object_pose().translation();
        // Carrying accelerates the load: touch firms the grip by a margin before moving off.
        if (I.opt.touch) I.force *= kCarryMargin;
        I.tcp_over_bottom = t.z() - (c.z() - o.size[2] / 2);
        I.obj_in_tcp = Eigen::Vector2d(c.x() - t.x(), c.y() - t.y());
        const std::array<double, 2> plate = env.plate_xy();
        I.target.goal = Eigen::Vector3d(plate[0] - I.obj_in_tcp.x() + uniform(I.rng, -0.008, 0.008),
                                 plate[1] - I.obj_in_tcp.y() + uniform(I.rng, -0.008, 0.008), I.target.p.z());
        I.clock.go(Phase::Transport);
      }
      break;
    case Phase::Transport:
      // Touch notices a drop on the way (the fingers lose the bottle) and starts over.
      if (I.opt.touch && grip < kContact && I.retries < I.opt.max_retries) {
        retry();
        break;
      }
      // The bottle sliding down in the hand (slip) calls for a firmer grip at once.
      if (I.opt.touch && slip() > kSlip) {
        I.force *= 1.3;
        I.tcp_over_bottom += slip();  // where the bottle now sits in the hand
      }
      if (I.move(env)) {
        I.target.goal.z() = env.plate_top() + I.tcp_over_bottom + 0.004;
        I.clock.go(Phase::Lower);
      }
      break;
    case Phase::Lower:
      if (I.move(env) && I.clock.timer > I.pause) I.clock.go(Phase::Release);
      break;
    case Phase::Release:
      if (open_step(0.03) && I.clock.timer > I.pause) {
        I.target.goal = I.target.p - kBackOff * I.approach + Eigen::Vector3d(0, 0, 0.08);
        I.clock.go(Phase::Retreat);
      }
      break;
    case Phase::Retreat:
      if (I.move(env)) I.clock.go(Phase::Hold);
      break;
    case Phase::Hold:
      break;
    case Phase::Reopen:
      // Open, back away from the bottle and plan the next attempt from where it stands now.
      if (I.clock.timer == 1) I.target.goal = I.target.p - kBackOff * I.approach + Eigen::Vector3d(0, 0, 0.02);
      if (open_step(0.03) && I.move(env)) {
        I.new_offset();
        I.plan_grasp(env);
        I.clock.go(Phase::Approach);
      }
      break;
  }
  I.apply_curl();
  EffectorCommand cmd = I.target.command();
  cmd.effector_q = I.hand_q;
  return detail::action_for(env, cmd);
}

}  // namespace vtla::tasks
