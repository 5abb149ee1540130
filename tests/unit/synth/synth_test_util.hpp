#pragma once
// Helpers the synthetic-ObjTac tests share: whether this machine can render (datagen needs EGL for
// the video) and a file's bytes, for byte-for-byte comparisons of generated data.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "vtla/sim/sim.hpp"

namespace vtla::test {

inline bool egl_available() {
  try {
    sim::Scene s = sim::Scene::from_xml("<mujoco><worldbody><geom type=\"sphere\" size=\"0.1\"/></worldbody></mujoco>", "egl_probe.xml");
    sim::Renderer r(s, 8, 8);
    return true;
  } catch (const sim::EglError& e) {
    if (e.unavailable()) return false;
    throw;
  }
}

inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace vtla::test
