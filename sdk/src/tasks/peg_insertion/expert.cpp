// The scripted peg-insertion expert (docs/tasks.md, "peg_insertion"): a phase machine over the peg's
// pose as vision sees it before the grasp (with a seeded error of a few millimetres) and the
// hole's known pose. Touch decides three things: the grip (close to a pad force, check it after
// lifting, retry), where the peg sits along the pads (the tactile contact centroid; without touch
// the nominal grasp is assumed) and the insertion (a stall or a shear rise above the hole lifts
// the peg and retries at the next point of a spiral; without touch it pushes down once).
#include <algorithm>
#include <cmath>
#include <random>

#include "tasks/common/expert_motion.hpp"
#include "tasks/common/geometry.hpp"
#include "vtla/tasks/peg_insertion.hpp"
#include "vtla/core/error.hpp"

namespace vtla::tasks {

namespace {

using detail::tool_down;
using detail::uniform;

enum class Phase { Approach, Descend, Close, Lift, Transport, Align, Insert, Backoff, Hold, Reopen };
constexpr const char* kPhaseNames[] = {"approach", "descend", "close",   "lift", "transport",
                                       "align",    "insert",  "backoff", "hold", "reopen"};

// x folded into (-period/2, period/2].
double fold(double x, double period) {
  x = std::fmod(x, period);
  if (x > period / 2) x -= period;
  if (x <= -period / 2) x += period;
  return x;
}

double yaw_of(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

constexpr double kContact = 0.3;        // N: a pad feels the peg
constexpr double kBlockedShear = 1.2;   // N: the pads' vertical shear change that means "blocked"
constexpr double kStall = 0.0025;       // m: the TCP lagging its command by this much is a stall
constexpr double kPeggedAbove = 0.004;  // m: the peg's bottom starts this far above the hole top
constexpr double kSpiral = 0.0006;      // m: spiral radius step of the insertion search

}  // namespace

struct PegExpert::Impl {
  ExpertOptions opt;
  std::mt19937_64 rng;
  detail::PhaseClock<Phase> clock{Phase::Approach, kPhaseNames};
  int grasp_retries = 0, insert_retries = 0, tries = 0;
  // Seeded style of this demonstration.
  double speed = 0.2, close_rate = 0.0012, pause = 4, force = 5.0, insert_speed = 0.015, squeeze = 0.003;
  Eigen::Vector2d vision_error = Eigen::Vector2d::Zero();  // vision's error of the peg's position
  double height_offset = 0.0;
  // The commanded target and opening.
  detail::ToolTarget target;
  double width = 0.085;
  // The grasp plan and what the expert believes about the peg in the hand.
  double grasp_yaw = 0, in_hand_yaw = 0, nominal_y = 0, grasp_z = 0, below = 0;
  double lift_peg_z0 = 0, lift_tcp_z0 = 0;
  Eigen::Vector2d in_hand = Eigen::Vector2d::Zero();  // peg axis in the tool frame (x, y)
  // The insertion.
  double insert_yaw = 0, shear0 = 0;
  Eigen::Vector2d search = Eigen::Vector2d::Zero();

  // The pick-and-place motion, at the phase's speed cap and a 4 mm following tolerance.
  bool move(const PegInsertionEnv& env, double v_max) {
    return target.move(env.tcp_pose().translation(), env.dt(), v_max, clock.timer, 0.004);
  }

  // The grasp from the peg's pose as vision sees it: across two faces (square), a face and the
  // opposite edge (triangle) or the axis (round), the pads' centre 20 mm below the top.
  void plan_grasp(const PegInsertionEnv& env) {
    const PegSpec& peg = env.peg();
    const Eigen::Isometry3d T = env.object_pose();
    const double psi = yaw_of(T.linear());
    nominal_y = 0.0;
    if (peg.shape == "square") {
      grasp_yaw = psi - std::round(psi / (M_PI / 2)) * (M_PI / 2);
    } else if (peg.shape == "triangle") {
      // Tool y along psi + j 60 deg: even j puts a face on the +y (left) pad, odd j on the right.
      const long j = std::lround(-psi / (M_PI / 3));
      grasp_yaw = psi + j * (M_PI / 3);
      nominal_y = (j % 2 == 0 ? 1.0 : -1.0) * peg.grasp_offset();  // the axis sits toward the face
    } else {
      grasp_yaw = 0.0;
    }
    in_hand_yaw = psi - grasp_yaw;
    const Eigen::Matrix3d R = tool_down(grasp_yaw);
    const Eigen::Vector2d seen = T.translation().head<2>() + vision_error;
    const Eigen::Vector2d tcp = seen - nominal_y * R.col(1).head<2>();
    const double bottom = T.translation().z() - peg.length / 2;
    grasp_z = bottom + peg.length - 0.02 + height_offset;
    target.goal_q = Eigen::Quaterniond(R);
    target.goal = Eigen::Vector3d(tcp.x(), tcp.y(), grasp_z + 0.10);
  }

  // The peg's axis along the pads (tool x) from the tactile contact centroid. For a triangle the
  // pad on its edge (a line contact) is read; otherwise both pads' centroids are averaged.
  double touch_in_hand_x(const PegInsertionEnv& env) const {
    const std::array<double, 2> c = env.pad_contact_centroid_x();
    double sum = 0;
    int n = 0;
    for (int k = 0; k < 2; ++k) {
      if (env.peg().shape == "triangle" && ((nominal_y > 0) == (k == 0))) continue;  // the face pad
      if (std::isnan(c[static_cast<size_t>(k)])) continue;
      sum += c[static_cast<size_t>(k)];
      ++n;
    }
    return n > 0 ? sum / n : 0.0;
  }

  // The pads' shear along the tool axis (left pad y = +tool z, right pad y = -tool z).
  static double vertical_shear(const PegInsertionEnv& env) {
    const auto f = env.pad_totals();
    return f[0].fy - f[1].fy;
  }

  // The TCP target over the hole for the current search offset, at `peg_bottom_z`.
  Eigen::Vector3d over_hole(const PegInsertionEnv& env, double peg_bottom_z) const {
    const Eigen::Matrix3d R = tool_down(insert_yaw);
    const std::array<double, 2> h = env.hole_xy();
    const Eigen::Vector2d axis = in_hand.x() * R.col(0).head<2>() + in_hand.y() * R.col(1).head<2>();
    const Eigen::Vector2d tcp = Eigen::Vector2d(h[0], h[1]) + search - axis;
    return Eigen::Vector3d(tcp.x(), tcp.y(), peg_bottom_z + below);
  }

  void start_lift(const PegInsertionEnv& env) {
    lift_peg_z0 = env.object_pose().translation().z();
    lift_tcp_z0 = env.tcp_pose().translation().z();
    target.goal.z() = grasp_z + 0.08;
    clock.go(Phase::Lift);
  }
};

PegExpert::PegExpert(const PegInsertionEnv& env, ExpertOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.opt = options;
  I.rng.seed(options.seed ^ 0x9E3779B97F4A7C15ull);
  I.speed = uniform(I.rng, 0.15, 0.22);
  I.close_rate = uniform(I.rng, 0.0008, 0.0015);
  I.pause = std::round(uniform(I.rng, 3, 7));
  I.force = uniform(I.rng, 4.0, 6.0);
  I.insert_speed = uniform(I.rng, 0.012, 0.02);
  I.vision_error = Eigen::Vector2d(uniform(I.rng, -0.0025, 0.0025), uniform(I.rng, -0.0025, 0.0025));
  I.height_offset = uniform(I.rng, -0.002, 0.002);
  I.target.start_at(env.tcp_pose());
  I.width = env.gripper_width();
  I.plan_grasp(env);
}

PegExpert::~PegExpert() = default;
int PegExpert::retries() const { return impl_->grasp_retries + impl_->insert_retries; }
int PegExpert::grasp_retries() const { return impl_->grasp_retries; }
int PegExpert::insert_retries() const { return impl_->insert_retries; }
std::string PegExpert::phase() const { return impl_->clock.name(); }
Eigen::Vector2d PegExpert::peg_in_hand() const { return impl_->in_hand; }

Eigen::VectorXd PegExpert::act(const PegInsertionEnv& env) {
  Impl& I = *impl_;
  const double max_w = env.effector().action_space().high.back();
  const PegSpec& peg = env.peg();
  // What vision tells of the width across the pads: the side, or face to opposite edge.
  const double seen_width = peg.grasp_width();
  const std::array<double, 2> f = env.pad_normal_forces();
  I.clock.tick();
  // A failed grasp: open (after setting the peg back down where it was grasped, when it may still
  // hang in the fingers), rise, re-plan from where the peg is now.
  auto regrasp = [&](bool set_down) {
    ++I.grasp_retries;
    I.force *= 1.5;
    I.target.goal = I.target.p;
    if (set_down) I.target.goal.z() = I.grasp_z;
    I.clock.go(Phase::Reopen);
  };
  switch (I.clock.phase) {
    case Phase::Approach:
      I.width += std::clamp(std::min(max_w, seen_width + 0.03) - I.width, -0.003, 0.003);  // open to 30 mm over the peg
      if (I.move(env, I.speed)) {
        I.target.goal.z() = I.grasp_z;
        I.clock.go(Phase::Descend);
      }
      break;
    case Phase::Descend:
      if (I.move(env, I.speed) && I.clock.timer > I.pause) I.clock.go(Phase::Close);
      break;
    case Phase::Close:
      if (I.opt.touch) {
        // Both pads press with the grip target on average (the peg may rock between them).
        const bool both = f[0] + f[1] >= 2 * I.force && std::min(f[0], f[1]) >= 0.5 * I.force;
        if (!both) I.width = std::max(0.0, I.width - I.close_rate);
        if (both && I.clock.timer > 3) I.start_lift(env);
        else if (env.gripper_width() < seen_width - 0.012 && std::max(f[0], f[1]) < kContact && I.grasp_retries < I.opt.max_retries)
          regrasp(false);  // closed past the peg without feeling it: a missed grasp
      } else {
        const double target = std::max(0.0, seen_width - I.squeeze);
        I.width = std::max(target, I.width - I.close_rate);
        if (I.width <= target && I.clock.timer > 12 + I.pause) I.start_lift(env);
      }
      break;
    case Phase::Lift:
      if (I.move(env, I.speed) && I.clock.timer > I.pause) {
        const double peg_rise = env.object_pose().translation().z() - I.lift_peg_z0;
        const double tcp_rise = env.tcp_pose().translation().z() - I.lift_tcp_z0;
        const bool held = f[0] >= kContact && f[1] >= kContact && peg_rise > 0.9 * tcp_rise;
        if (I.opt.touch && !held && I.grasp_retries < I.opt.max_retries) {
          regrasp(true);
          break;
        }
        // What the expert believes about the peg in the hand: its bottom `below` the TCP as
        // grasped, its axis along the pads from touch (or the nominal grasp without it).
        I.below = peg.length - 0.02 + I.height_offset;
        I.in_hand = Eigen::Vector2d(I.opt.touch ? I.touch_in_hand_x(env) : 0.0, I.nominal_y);
        I.shear0 = Impl::vertical_shear(env);
        // The tool yaw that turns the peg onto the hole (the smallest turn from the grasp yaw).
        const double target = env.hole_yaw() - I.in_hand_yaw;
        const double sym = peg.symmetry();
        I.insert_yaw = sym > 0 ? I.grasp_yaw + fold(target - I.grasp_yaw, sym) : I.grasp_yaw;
        I.target.goal_q = Eigen::Quaterniond(tool_down(I.insert_yaw));
        I.target.goal = I.over_hole(env, env.hole_top() + 0.04);
        I.target.goal += Eigen::Vector3d(uniform(I.rng, -0.01, 0.01), uniform(I.rng, -0.01, 0.01), 0.0);  // a loose waypoint
        I.clock.go(Phase::Transport);
      }
      break;
    case Phase::Transport:
      if (I.opt.touch && std::max(f[0], f[1]) < kContact && I.grasp_retries < I.opt.max_retries) {
        regrasp(false);  // dropped on the way
        break;
      }
      if (I.move(env, I.speed)) {
        I.target.goal = I.over_hole(env, env.hole_top() + kPeggedAbove);
        I.clock.go(Phase::Align);
      }
      break;
    case Phase::Align:
      if (I.move(env, 0.05) && I.clock.timer > I.pause) {
        I.shear0 = Impl::vertical_shear(env);
        // Down past the success depth: touch stops early when blocked.
        I.target.goal = I.over_hole(env, env.hole_top() - env.insertion_depth() - 0.004);
        ++I.tries;
        I.clock.go(Phase::Insert);
      }
      break;
    case Phase::Insert: {
      I.move(env, I.insert_speed);
      if (!I.opt.touch) break;  // pushes down at the planned pose once, and waits
      const double lag = env.tcp_pose().translation().z() - I.target.p.z();
      const double shear = std::abs(Impl::vertical_shear(env) - I.shear0);
      const bool blocked = (lag > kStall || shear > kBlockedShear) && I.clock.timer > 3;
      if (blocked && I.tries < PegExpert::kInsertTries) {
        // Lift back above the hole and try the next point of a spiral around the estimate.
        ++I.insert_retries;
        const double k = I.tries;
        const double r = kSpiral * std::sqrt(k);
        const double a = 2.39996 * k;  // the golden angle: points spread evenly over the disc
        I.search = Eigen::Vector2d(r * std::cos(a), r * std::sin(a));
        I.target.p.z() = env.tcp_pose().translation().z();  // stop pushing
        I.target.goal = I.target.p + Eigen::Vector3d(0, 0, 0.003);
        I.clock.go(Phase::Backoff);
      }
      break;
    }
    case Phase::Backoff:
      if (I.move(env, 0.05) && I.clock.timer > 2) {
        I.target.goal = I.over_hole(env, env.hole_top() + kPeggedAbove);
        I.clock.go(Phase::Align);
      }
      break;
    case Phase::Hold:
      break;
    case Phase::Reopen:
      if (!I.move(env, I.speed)) break;
      I.width = std::min(max_w, I.width + 0.003);
      if (I.width >= std::min(max_w, seen_width + 0.03)) {
        I.vision_error = Eigen::Vector2d(uniform(I.rng, -0.0025, 0.0025), uniform(I.rng, -0.0025, 0.0025));
        I.plan_grasp(env);
        I.clock.go(Phase::Approach);
      }
      break;
  }
  return detail::gripper_action(env, I.target, I.width);
}

}  // namespace vtla::tasks
