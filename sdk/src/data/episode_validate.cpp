// Shape rules of an in-memory Episode (docs/data.md, "Episode format").
#include "vtla/core/error.hpp"
#include "vtla/data/episodes.hpp"

namespace vtla {

namespace {

void check_length(const std::vector<int64_t>& shape, int64_t T, const std::string& what, const std::string& name) {
  if (shape[0] != T)
    throw Error(what, name + " has " + std::to_string(shape[0]) + " time steps, actions have " + std::to_string(T));
}

void check_image(const ByteArray& img, int64_t T, const std::string& what, const std::string& name) {
  if (img.empty()) return;
  validate_array(img, what + ": " + name, 4);
  check_length(img.shape, T, what, name);
  if (img.shape[3] != 3) throw Error(what, name + " must be [T, H, W, 3], got " + shape_string(img.shape));
}

}  // namespace

void validate_episode(const Episode& ep, const std::string& what) {
  validate_array(ep.actions, what + ": actions", 2);
  const int64_t T = ep.actions.shape[0];
  if (T < 1) throw Error(what, "an episode needs at least one time step");
  validate_array(ep.state, what + ": obs/state", 2);
  check_length(ep.state.shape, T, what, "obs/state");
  if (!ep.robot_q.empty()) {
    validate_array(ep.robot_q, what + ": obs/robot_q", 2);
    check_length(ep.robot_q.shape, T, what, "obs/robot_q");
  }
  check_image(ep.base_rgb, T, what, "obs/base_rgb");
  check_image(ep.wrist_rgb, T, what, "obs/wrist_rgb");
  for (const auto& [group, forces] : ep.tactile) {
    const std::string name = "obs/tactile/" + group;
    if (group.empty() || group.find('/') != std::string::npos || group == "." || group == "..")
      throw Error(what, "invalid tactile group name '" + group + "'");
    validate_array(forces, what + ": " + name, 3);
    check_length(forces.shape, T, what, name);
    if (forces.shape[2] != 3) throw Error(what, name + " must be [T, n_taxels, 3], got " + shape_string(forces.shape));
  }
  if (!(ep.attrs.fps >= 0.0)) throw Error(what, "fps must be >= 0");
}

}  // namespace vtla
