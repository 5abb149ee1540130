// A steady grasp gives a steady tactile picture (docs/sim.md, "Taxel pressure"): the scripted
// expert picks up a can and a box, then the arm holds still for 3 s while each pad's normal-force
// centroid and pressed area are tracked. The earlier contact-point model failed this: the
// centroid jumped between the ends of the pad from step to step.
#include <gtest/gtest.h>

#include <cstdio>

#include "build_registry.hpp"
#include "vtla/tactile/contact_stats.hpp"
#include "vtla/tasks/pick_place.hpp"

namespace vtla::tasks {
namespace {

const std::string kTask = std::string(VTLA_SOURCE_DIR) + "/configs/tasks/pick_place_gripper.yaml";

// Per pad, the steadiness over a 3 s hold (90 control steps) after the expert's lift.
std::vector<tactile::HoldStability> hold_after_lift(const std::string& object, uint64_t seed) {
  const TaskConfig t = TaskConfig::load(kTask);
  PickPlaceEnv env(t, make_effector(t, test::registry()), false);
  env.reset(object, seed, 0);
  PickPlaceExpert expert(env, {true, seed, 3});
  Eigen::VectorXd a = Eigen::VectorXd::Zero(10);
  while (!env.done() && expert.phase() != "transport") {
    a = expert.act(env);
    env.step(a);
  }
  EXPECT_EQ(expert.phase(), "transport") << object << ": " << env.failure();
  // Hold: no motion (identity rotation in 6D), the grip the expert commanded.
  Eigen::VectorXd hold(10);
  hold << 0, 0, 0, 1, 0, 0, 0, 1, 0, a[9];
  const tactile::TactileLayout layout = tactile::TactileLayout::load(t.layout);
  std::vector<std::vector<tactile::PadPressure>> steps(layout.pads.size());
  for (int k = 0; k < 90 && !env.done(); ++k) {
    env.step(hold);
    const TaskObservation o = env.observe();
    for (size_t p = 0; p < layout.pads.size(); ++p)
      steps[p].push_back(tactile::pad_pressure(o.tactile.pads[p], layout.pads[p].rows, layout.pads[p].cols, 0.1));
  }
  std::vector<tactile::HoldStability> out;
  for (size_t p = 0; p < steps.size(); ++p) {
    out.push_back(tactile::hold_stability(steps[p], 1.0));
    std::printf("%s, %s: %s\n", object.c_str(), layout.pads[p].name.c_str(), out.back().summary().c_str());
  }
  return out;
}

void expect_steady(const std::vector<tactile::HoldStability>& pads, const std::string& object) {
  ASSERT_EQ(pads.size(), 2u);
  for (size_t p = 0; p < pads.size(); ++p) {
    const tactile::HoldStability& h = pads[p];
    EXPECT_EQ(h.steps, 90) << object << " pad " << p << ": pressed through the whole hold";
    EXPECT_LT(h.row_std, 0.5) << object << " pad " << p;
    EXPECT_LT(h.col_std, 0.5) << object << " pad " << p;
    EXPECT_LE(h.max_jump, 1.0) << object << " pad " << p;
    EXPECT_LT(h.active_variation, 0.2) << object << " pad " << p;
  }
}

TEST(PickPlaceTactileHold, CanHeldStillReadsASteadyLine) { expect_steady(hold_after_lift("can", 5), "can"); }

TEST(PickPlaceTactileHold, BoxHeldStillReadsASteadyPatch) { expect_steady(hold_after_lift("milk_carton", 5), "milk_carton"); }

}  // namespace
}  // namespace vtla::tasks
