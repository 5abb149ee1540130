// DART-style action noise around any controller (vtla/tasks/action_noise.hpp): an
// Ornstein-Uhlenbeck offset on the commanded TCP position, executed but not recorded.
#include "vtla/tasks/action_noise.hpp"

#include <cmath>
#include <random>
#include <string>

#include "vtla/core/error.hpp"

namespace vtla::tasks {

namespace {

class NoisyController : public Controller {
 public:
  NoisyController(std::unique_ptr<Controller> inner, ActionNoise noise) : inner_(std::move(inner)), noise_(noise) {
    if (!inner_) throw Error("action noise", "no controller to perturb");
    if (!(noise_.position_std >= 0.0) || !std::isfinite(noise_.position_std))
      throw Error("action noise", "position_std must be finite and >= 0, got " + std::to_string(noise_.position_std));
    if (!(noise_.correlation_steps >= 1.0) || !std::isfinite(noise_.correlation_steps))
      throw Error("action noise", "correlation_steps must be finite and >= 1, got " + std::to_string(noise_.correlation_steps));
    keep_ = std::exp(-1.0 / noise_.correlation_steps);
    fresh_ = noise_.position_std * std::sqrt(1.0 - keep_ * keep_);
  }

  void reset(TaskEnv& env, uint64_t seed) override {
    const std::vector<std::string>& names = env.effector().action_space().names;
    if (names.size() < 3 || names[0] != "dx" || names[1] != "dy" || names[2] != "dz")
      throw Error("action noise", "the effector's actions do not start with dx, dy, dz; cannot perturb its TCP position");
    inner_->reset(env, seed);
    // A stream of its own (not the expert's): the same seed with and without noise keeps the
    // expert's seeded style.
    rng_.seed(seed ^ 0x6e6f697365ULL);
    normal_.reset();
    // Start from the stationary distribution, so the first steps are perturbed like the rest.
    for (double& o : offset_) o = noise_.position_std * normal_(rng_);
  }

  ControlStep act(TaskEnv& env) override {
    ControlStep s = inner_->act(env);
    if (noise_.position_std == 0.0) return s;
    // A chunk's decoded command belongs to the chunk's frame, not to this step's state.
    if (s.command) throw Error("action noise", "the controller returns decoded commands (a learned policy?); noise perturbs actions only");
    Eigen::VectorXd executed = s.action;
    for (int i = 0; i < 3; ++i) {
      offset_[i] = keep_ * offset_[i] + fresh_ * normal_(rng_);
      executed[i] += offset_[i];
    }
    s.command = env.effector().decode(executed.transpose(), env.robot_state())[0];
    return s;
  }

  int retries() const override { return inner_->retries(); }

 private:
  std::unique_ptr<Controller> inner_;
  ActionNoise noise_;
  double keep_ = 0.0;   // the OU process's per-step correlation exp(-1 / correlation_steps)
  double fresh_ = 0.0;  // the std of each step's new draw, which keeps the stationary std at position_std
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  double offset_[3] = {0.0, 0.0, 0.0};
};

}  // namespace

std::unique_ptr<Controller> with_action_noise(std::unique_ptr<Controller> inner, ActionNoise noise) {
  return std::make_unique<NoisyController>(std::move(inner), noise);
}

}  // namespace vtla::tasks
