// Observation history (policy.observation.history, Diffusion Policy's 2 steps): the [B,T,...]
// observation format, every step reaching the chunk, and the errors for a history the fusion or the
// observation does not fit (fusion.concat's step-major order: tests/unit/dp/test_dp_heads.cpp).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "build_registry.hpp"
#include "error_of.hpp"
#include <ATen/CPUGeneratorImpl.h>

#include <cmath>

#include "vtla/policy/policy.hpp"

using namespace vtla;
using vtla::test::error_of;

namespace {

std::string variant(const std::string& name) { return std::string(VTLA_SOURCE_DIR) + "/configs/variants/" + name + ".yaml"; }

// DP's encoders and fusion with the deterministic regression head (no sampling noise).
Policy dp_regression(std::vector<std::string> more = {}) {
  PolicyOptions o;
  o.random_init = true;
  o.overrides = {"policy.action_head={type: action_head.regression, horizon: 16, action_dim: 10, cond_dim: 148}"};
  o.overrides.insert(o.overrides.end(), more.begin(), more.end());
  Policy p = Policy::from_config(variant("dp"), test::registry(), o);
  p.train(false);
  return p;
}

Observation step_of(const Observation& history, int64_t t) {
  Observation o;
  for (const auto& [k, v] : history.images) o.images[k] = v.select(1, t);
  for (const auto& [k, v] : history.tactile) o.tactile[k] = v.select(1, t);
  o.state = history.state.select(1, t);
  o.prompt = history.prompt;
  return o;
}

}  // namespace

TEST(PolicyHistory, ObservationsCarryTheStepsAfterTheBatch) {
  Policy p = dp_regression();
  ASSERT_EQ(p.history(), 2);
  const Observation obs = p.example_observation(3, 1);
  EXPECT_EQ(obs.images.at("images/base").sizes(), (std::vector<int64_t>{3, 2, 64, 64, 3}));
  EXPECT_EQ(obs.state.sizes(), (std::vector<int64_t>{3, 2, 10}));
  EXPECT_FALSE(obs.images.at("images/base").select(1, 0).equal(obs.images.at("images/base").select(1, 1)));
  // stack_history of the single steps is the same observation.
  const Observation again = stack_history({step_of(obs, 0), step_of(obs, 1)});
  EXPECT_TRUE(again.images.at("images/wrist").equal(obs.images.at("images/wrist")));
  EXPECT_TRUE(again.state.equal(obs.state));
  const ActionChunk c = p.act(obs, {}, ActOptions{.solve_ik = false});
  EXPECT_EQ(c.actions.sizes(), (std::vector<int64_t>{3, 16, 10}));
  EXPECT_EQ(c.commands.size(), 3u);
}

TEST(PolicyHistory, EveryStepReachesTheChunkAndBatchElementsStayApart) {
  Policy p = dp_regression();
  const Observation obs = p.example_observation(2, 2);
  const torch::Tensor a = p.predict(obs);
  // The older step matters: another image there gives another chunk (the newest unchanged).
  Observation older = obs;
  older.images["images/base"] = obs.images.at("images/base").clone();
  older.images["images/base"].select(1, 0).fill_(0);
  EXPECT_GT((p.predict(older) - a).abs().max().item<double>(), 1e-6);
  // Each element's chunk depends on its own history only.
  for (int64_t b = 0; b < 2; ++b) {
    Observation one;
    for (const auto& [k, v] : obs.images) one.images[k] = v.narrow(0, b, 1);
    one.state = obs.state.narrow(0, b, 1);
    one.prompt = {obs.prompt.at(static_cast<size_t>(b))};
    EXPECT_TRUE(torch::allclose(p.predict(one), a.narrow(0, b, 1), 1e-5, 1e-6)) << "element " << b;
  }
  // Training reads the same layout.
  torch::Generator g = at::detail::createCPUGenerator(0);
  p.train(true);
  EXPECT_TRUE(std::isfinite(p.loss(obs, torch::zeros({2, 16, 10}), g).item<double>()));
}

TEST(PolicyHistory, MismatchesAreClearErrors) {
  Policy p = dp_regression();
  // A single-step observation to a two-step policy names the key and the layout it needs.
  const Observation obs = p.example_observation(1, 0);
  std::string e = error_of([&] { p.predict(step_of(obs, 1)); });
  EXPECT_NE(e.find("images/"), std::string::npos) << e;
  EXPECT_NE(e.find("[B,2,...]"), std::string::npos) << e;
  EXPECT_NE(e.find("policy.observation.history"), std::string::npos) << e;
  // The observation's history and the fusion's disagree: refused at composition, naming both.
  e = error_of([] { dp_regression({"policy.observation.history=3"}); });
  EXPECT_NE(e.find("policy.fusion"), std::string::npos) << e;
  EXPECT_NE(e.find("history is 3"), std::string::npos) << e;
  // A fusion without a history (the prefix transformer) cannot take one.
  PolicyOptions o;
  o.random_init = true;
  o.overrides = {"policy.observation.history=2"};
  e = error_of([&] { Policy::from_config(variant("vla_pi0"), test::registry(), o); });
  EXPECT_NE(e.find("no history key"), std::string::npos) << e;
  // stack_history refuses steps that disagree.
  Observation a = step_of(obs, 0), b = step_of(obs, 1);
  b.state = torch::zeros({1, 9});
  e = error_of([&] { stack_history({a, b}); });
  EXPECT_NE(e.find("'state'"), std::string::npos) << e;
}
