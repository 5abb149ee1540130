// Threads from one place (vtla/policy/threading.hpp): LibTorch's and OpenBLAS's counts follow
// set_threads and runtime.threads; act()'s stage timings name every stage and add up.
#include <gtest/gtest.h>

#include <ATen/Parallel.h>

#include <numeric>
#include <string>
#include <vector>

#include "build_registry.hpp"
#include "vtla/core/error.hpp"
#include "vtla/policy/policy.hpp"
#include "vtla/policy/threading.hpp"

using namespace vtla;

TEST(Threading, OneCallSetsTorchAndBlas) {
  for (int n : {2, 1}) {
    set_threads(n);
    const ThreadingInfo t = threading_info();
    EXPECT_EQ(t.intra_op, n);
    EXPECT_EQ(at::get_num_threads(), n);
    if (t.blas_runtime != "none") EXPECT_EQ(t.blas, n) << t.summary();
    EXPECT_NE(t.summary().find("torch " + std::to_string(n) + " thread"), std::string::npos) << t.summary();
  }
  EXPECT_THROW(set_threads(0), Error);
}

TEST(Threading, RuntimeThreadsOfTheConfigApplyBeforeComposing) {
  PolicyOptions o;
  o.random_init = true;
  o.overrides = {"runtime.threads=2"};
  Policy p = Policy::from_config(VTLA_SOURCE_DIR "/configs/variants/vla_pi0.yaml", test::registry(), o);
  EXPECT_EQ(threading_info().intra_op, 2);
  set_threads(1);
}

TEST(Threading, ActReportsEveryStageInOrder) {
  PolicyOptions o;
  o.random_init = true;
  Policy p = Policy::from_config(VTLA_SOURCE_DIR "/configs/variants/omnivtla.yaml", test::registry(), o);
  p.train(false);
  Observation obs = p.example_observation(1, 0);
  std::vector<StageTime> stages;
  ActOptions a;
  a.timings = &stages;
  ActionChunk with = p.act(obs, {}, a);
  std::vector<std::string> names;
  for (const StageTime& s : stages) {
    names.push_back(s.stage);
    EXPECT_GE(s.ms, 0.0) << s.stage;
  }
  const std::vector<std::string> expected = {"prepare", "encoder.0 encoder.vit", "encoder.1 encoder.text",
                                             "encoder.2 encoder.dual", "fusion fusion.prefix_transformer",
                                             "action_head action_head.flow_matching", "decode"};
  EXPECT_EQ(names, expected);
  // Timing changes nothing.
  ActionChunk without = p.act(obs);
  EXPECT_TRUE(torch::equal(with.actions, without.actions));
}
