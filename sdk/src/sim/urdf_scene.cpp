// The project's URDFs as MuJoCo scenes. mj_loadXML reads URDF, but by default fuses links hung on
// fixed joints into their parents, which would erase the tactile pad links the sensing needs. The
// URDF text is given MuJoCo's <mujoco><compiler .../></mujoco> extension element and compiled
// from memory under the file's name, so errors still name the file.
#include "vtla/core/error.hpp"
#include "vtla/core/urdf_limits.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::sim {

Scene Scene::load_urdf(const std::string& path) {
  std::string text = read_urdf_file(path);
  check_urdf_limits(text, path);  // before MuJoCo's XML parser builds a DOM node per element
  if (text.find("<mujoco") == std::string::npos) {
    size_t robot = text.find("<robot");
    size_t close = robot == std::string::npos ? robot : text.find('>', robot);
    if (close == std::string::npos) throw Error(path, "not a URDF: no <robot> element");
    // discardvisual: visual geoms would double every collision box; primitive-only models lose nothing.
    text.insert(close + 1, "\n  <mujoco><compiler fusestatic=\"false\" discardvisual=\"true\"/></mujoco>");
  }
  // from_xml reports errors under `path`; the virtual file keeps the .urdf name for MuJoCo.
  return from_xml(text, path);
}

}  // namespace vtla::sim
