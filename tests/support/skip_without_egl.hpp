#pragma once
// The one test for "can this machine render?": egl_unavailable() renders an 8 x 8 frame of a
// one-sphere scene and returns why EGL cannot be had (no driver, no surfaceless platform, no
// device), or nothing when it rendered. SKIP_WITHOUT_EGL() skips the current test in that case
// only (the sole reason rendering tests skip); any other error fails the test.
#include <gtest/gtest.h>

#include <optional>
#include <string>

#include "vtla/sim/sim.hpp"

namespace vtla::test {

inline std::optional<std::string> egl_unavailable() {
  try {
    sim::Scene s = sim::Scene::from_xml("<mujoco><worldbody><geom type=\"sphere\" size=\"0.1\"/></worldbody></mujoco>",
                                        "egl_probe.xml");
    sim::Renderer r(s, 8, 8);
    return std::nullopt;
  } catch (const sim::EglError& e) {
    if (e.unavailable()) return std::string(e.what());
    throw;
  }
}

}  // namespace vtla::test

#define SKIP_WITHOUT_EGL()                                               \
  do {                                                                   \
    if (const auto why = ::vtla::test::egl_unavailable())                \
      GTEST_SKIP() << "EGL unavailable on this machine: " << *why;       \
  } while (0)
