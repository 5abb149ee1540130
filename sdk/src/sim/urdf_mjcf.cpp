// A URDF turned into MJCF by MuJoCo itself: compile it as Scene::load_urdf does (pads kept as their
// own bodies), write the compiled model back with mj_saveLastXML, and cut out the <asset> and
// <worldbody> contents so SceneBuilder can place them in a larger scene. mj_saveLastXML writes the
// model MuJoCo parsed last in this process, so compiling and saving hold the process-wide parse
// lock that every Scene load takes too (detail::model_parse_mutex): no load on another thread can
// come between them, and scenes may be assembled on several threads at once.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "sim/scene_impl.hpp"
#include "vtla/core/error.hpp"

namespace vtla::sim::detail {

namespace {

// The text between <tag> and </tag> (the first pair), "" when the element is absent or empty.
std::string inner(const std::string& xml, const std::string& tag) {
  const std::string open = "<" + tag + ">", close = "</" + tag + ">";
  const size_t a = xml.find(open);
  if (a == std::string::npos) return {};
  const size_t b = xml.find(close, a);
  if (b == std::string::npos) return {};
  return xml.substr(a + open.size(), b - a - open.size());
}

}  // namespace

MjcfParts urdf_as_mjcf(const std::string& urdf_path) {
  std::lock_guard<std::recursive_mutex> guard(model_parse_mutex());
  Scene robot = Scene::load_urdf(urdf_path);
  namespace fs = std::filesystem;
  const fs::path tmp = fs::temp_directory_path() / ("vtla_urdf_" + std::to_string(::getpid()) + "_" +
                                                    std::to_string(reinterpret_cast<uintptr_t>(&robot)) + ".xml");
  char err[1024] = {0};
  const int ok = mj_saveLastXML(tmp.string().c_str(), robot.model(), err, sizeof err);
  std::stringstream text;
  {
    std::ifstream in(tmp);
    text << in.rdbuf();
  }
  std::error_code ec;
  fs::remove(tmp, ec);
  if (!ok) throw Error(urdf_path, std::string("MuJoCo could not write the converted model: ") + (err[0] ? err : "unknown error"));
  const std::string xml = text.str();
  MjcfParts parts;
  parts.assets = inner(xml, "asset");
  parts.worldbody = inner(xml, "worldbody");
  if (parts.worldbody.find("<body") == std::string::npos)
    throw Error(urdf_path, "the converted model has no bodies under <worldbody>");
  // MuJoCo writes defaults only when the URDF's model sets them; a converted URDF with its own
  // default classes would lose them here, so refuse rather than change the robot's contacts.
  if (xml.find("<default class=") != std::string::npos)
    throw Error(urdf_path, "the converted model uses MJCF default classes, which a merged scene would not carry");
  return parts;
}

}  // namespace vtla::sim::detail
