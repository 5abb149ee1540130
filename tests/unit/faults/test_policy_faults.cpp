// SIGKILL during Policy::save (a checkpoint directory: config.yaml, weights.safetensors,
// norm_stats.safetensors, assets/) and during training checkpoints (write_checkpoint:
// RUN_DIR/checkpoints/<step>/, keep-last-K, `last`), on a tiny vla_pi0 policy. Each version has
// its own weights and statistics; the target is read back with Policy::load and, for checkpoints,
// latest_checkpoint + read_checkpoint (the resume path) and Policy::load of `last`.
#include <torch/torch.h>

#include <cmath>
#include <filesystem>

#include "build_registry.hpp"
#include "fault_test_util.hpp"
#include "vtla/core/tensor_io.hpp"
#include "vtla/data/norm_stats.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/train/checkpoint.hpp"

namespace vtla::test {
namespace {

namespace fs = std::filesystem;

const std::string kVariant = std::string(VTLA_SOURCE_DIR) + "/configs/variants/vla_pi0.yaml";

class PolicyFaults : public FaultDir {
 protected:
  void SetUp() override {
    FaultDir::SetUp();
    PolicyOptions o;
    o.random_init = true;
    policy_ = std::make_unique<Policy>(Policy::from_config(kVariant, registry(), o));
    check_ = std::make_unique<Policy>(Policy::from_config(kVariant, registry(), o));
    torch::NoGradGuard no_grad;
    for (const auto& [k, t] : policy_->state_dict()) base_[k] = t.detach().clone();
  }

  // Version v: every floating-point tensor is the base plus v; statistics with count v.
  TensorMap weights(int64_t v) const {
    TensorMap out;
    for (const auto& [k, t] : base_) out[k] = t.is_floating_point() ? t + static_cast<double>(v) : t;
    return out;
  }
  NormStats stats(int64_t v) const {
    NormStats s;
    auto dims = [&](int64_t n) {
      DimStats d;
      for (int64_t i = 0; i < n; ++i)
        d.mean.push_back(static_cast<float>(v) + 0.01f * i), d.std.push_back(1.0f + 0.1f * i), d.min.push_back(-1.0f),
            d.max.push_back(1.0f + static_cast<float>(v));
      return d;
    };
    s.state = dims(policy_->state_dim()), s.actions = dims(policy_->action_dim()), s.count = v;
    return s;
  }
  void become(int64_t v) {
    policy_->load_state_dict(weights(v), true);
    policy_->set_norm_stats(stats(v));
  }
  // Which version `sd` holds; throws when its tensors are not all one version's.
  int64_t version_of(const TensorMap& sd, const std::string& what) const {
    std::optional<int64_t> v;
    for (const auto& [k, t] : base_) {
      if (!t.is_floating_point() || t.numel() == 0) continue;
      const auto it = sd.find(k);
      if (it == sd.end()) throw std::runtime_error(what + ": no tensor " + k);
      if (!v) v = std::llround((it->second.flatten()[0] - t.flatten()[0]).item<double>());
      if (!torch::equal(it->second, t + static_cast<double>(*v)))
        throw std::runtime_error(what + ": tensor " + k + " is not version " + std::to_string(*v) + "'s");
    }
    if (!v) throw std::runtime_error(what + ": no weights");
    return *v;
  }
  int64_t loaded_policy_version(const std::string& dir) const {
    const Policy p = Policy::load(dir, registry());
    const int64_t v = version_of(p.state_dict(), dir);
    if (!p.norm_stats() || p.norm_stats()->count != v || p.norm_stats()->state.mean != stats(v).state.mean)
      throw std::runtime_error(dir + ": norm_stats.safetensors is not version " + std::to_string(v) + "'s");
    return v;
  }

  std::unique_ptr<Policy> policy_, check_;
  TensorMap base_;
};

TEST_F(PolicyFaults, PolicySave) {
  const std::string target = (dir_ / "policy").string();
  WriterUnderTest w;
  w.name = "Policy::save (directory)";
  w.target = target;
  w.prepare = [&](int64_t v) { become(v); };
  w.write = [&](int64_t) { policy_->save(target); };
  w.observe = [&]() -> std::optional<int64_t> {
    for (const auto& e : fs::directory_iterator(dir_))
      if (e.path().filename().string().rfind('.', 0) != 0 && e.path() != fs::path(target))
        throw std::runtime_error("'" + e.path().string() + "' is visible beside the policy");
    if (!fs::exists(target)) return std::nullopt;
    return loaded_policy_version(target);
  };
  expect_atomic(w, 301);
}

TEST_F(PolicyFaults, TrainingCheckpoints) {
  const fs::path run = dir_ / "run";
  const fs::path root = run / "checkpoints";
  // An optimiser with state to save: one AdamW step.
  torch::optim::AdamW optimizer(policy_->parameters(), torch::optim::AdamWOptions(1e-3));
  {
    torch::Tensor loss = torch::zeros({});
    for (const torch::Tensor& p : policy_->parameters()) loss = loss + p.square().sum();
    loss.backward();
    optimizer.step();
  }
  torch::optim::AdamW check_optimizer(check_->parameters(), torch::optim::AdamWOptions(1e-3));
  WriterUnderTest w;
  w.name = "training checkpoint (write_checkpoint, keep 2)";
  w.target = (root / "last").string();
  w.prepare = [&](int64_t v) { become(v); };
  w.write = [&](int64_t v) { train::write_checkpoint(run.string(), v, *policy_, nullptr, optimizer, 2); };
  w.recover = [&] { train::remove_stale_temporaries(run.string()); };  // what `vtla train --resume` does first
  w.observe = [&]() -> std::optional<int64_t> {
    const std::optional<std::string> latest = train::latest_checkpoint(run.string());
    if (!latest) return std::nullopt;
    // Every step folder a listing shows is a whole checkpoint of its own step (the resume loader).
    // A kill after a new step went into place but before pruning leaves one more: pruning catches
    // up at the next write.
    for (const auto& e : fs::directory_iterator(root)) {
      const std::string n = e.path().filename().string();
      if (n.rfind('.', 0) == 0 || n == "last") continue;
      if (train::read_checkpoint(e.path().string(), *check_, nullptr, check_optimizer) != std::stoll(n))
        throw std::runtime_error(e.path().string() + ": trainer_state.yaml names another step");
      if (version_of(check_->state_dict(), e.path().string()) != std::stoll(n))
        throw std::runtime_error(e.path().string() + ": raw weights of another step");
    }
    const int64_t step = std::stoll(fs::path(*latest).filename().string());
    // `last` is a complete checkpoint: the newest, or the one before it when the kill fell between
    // renaming the new step into place and re-pointing the link.
    const int64_t last = loaded_policy_version((root / "last").string());
    if (last != step && last != step - 1)
      throw std::runtime_error("`last` is step " + std::to_string(last) + ", the newest complete one " + std::to_string(step));
    if (fs::read_symlink(root / "last") != fs::path(std::to_string(last))) throw std::runtime_error("`last` links elsewhere");
    return step;
  };
  expect_atomic(w, 302);
}

}  // namespace
}  // namespace vtla::test
