// The policy a command runs, as `vtla act`, `vtla serve` and `vtla rollout` name it: a variant
// config (composed with --random-init or its init: sources) or a checkpoint directory, with
// --weights loading a checkpoint's weights and norm stats on top.
#include <filesystem>

#include "commands.hpp"
#include "vtla/core/error.hpp"
#include "vtla/policy/policy.hpp"

namespace fs = std::filesystem;

namespace vtla::cli {

Policy open_policy(const PolicyArgs& a) {
  Policy policy = [&] {
    if (fs::is_directory(a.config)) return Policy::load(a.config, default_registry());
    if (!fs::exists(a.config))
      throw Error(a.command, "'" + a.config + "' is neither a variant config nor a checkpoint directory");
    PolicyOptions o;
    o.scale = a.scale;
    o.overrides = a.sets;
    if (a.random_init) o.overrides.push_back("runtime.seed=" + std::to_string(a.seed));
    if (a.threads > 0) o.overrides.push_back("runtime.threads=" + std::to_string(a.threads));
    o.random_init = a.random_init || !a.weights.empty();
    return Policy::from_config(a.config, default_registry(), o);
  }();
  if (!a.weights.empty()) {
    Policy ckpt = Policy::load(a.weights, default_registry());
    policy.load_state_dict(ckpt.state_dict(), true);
    if (ckpt.norm_stats()) policy.set_norm_stats(*ckpt.norm_stats());
  }
  return policy;
}

}  // namespace vtla::cli
