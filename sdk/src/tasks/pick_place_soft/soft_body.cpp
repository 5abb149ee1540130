// An object's `soft:` block (vtla/tasks/pick_place_soft.hpp, docs/tasks.md "pick_place_soft"): parsing
// with errors that name the key, and the shell's particle count.
#include <algorithm>
#include <cmath>

#include "vtla/tasks/pick_place_soft.hpp"
#include "vtla/core/error.hpp"

namespace vtla::tasks {

int SoftBodySpec::particles() const {
  const int inner = std::max(0, count[0] - 2) * std::max(0, count[1] - 2) * std::max(0, count[2] - 2);
  return count[0] * count[1] * count[2] - inner;
}

SoftBodySpec SoftBodySpec::parse(const ObjectSpec& o) {
  const std::string who = "object '" + o.name + "': ";
  const ConfigNode* block = o.node.find("soft");
  if (!block) throw Error(o.node.loc().str(), who + "shape " + o.shape + " needs a soft: block (soft.count, soft.stiffness, ...)");
  const ConfigNode& s = *block;
  if (!s.is_map()) throw Error(s.loc().str(), who + "soft must be a map (soft.count, soft.stiffness, ...)");
  for (const std::string& key : s.keys())
    if (key != "count" && key != "particle_radius" && key != "stiffness" && key != "damping")
      throw Error(s.key_loc(key).str(), who + "unknown key soft." + key + " (keys: count, particle_radius, stiffness, damping)");
  SoftBodySpec b;
  if (const ConfigNode* c = s.find("count")) {
    const std::vector<int64_t> v = c->as_int_list();
    if (v.size() != 3) throw Error(c->loc().str(), who + "soft.count needs 3 integers, got " + std::to_string(v.size()));
    for (size_t i = 0; i < 3; ++i) {
      if (v[i] < 2 || v[i] > 12) throw Error(c->loc().str(), who + "soft.count entries must be in [2, 12], got " + std::to_string(v[i]));
      b.count[i] = static_cast<int>(v[i]);
    }
  }
  // MuJoCo's composite has one spacing: size[i] = spacing * (count[i] - 1) on every axis.
  b.spacing = o.size[0] / (b.count[0] - 1);
  for (size_t i = 1; i < 3; ++i) {
    const double si = o.size[i] / (b.count[i] - 1);
    if (std::abs(si - b.spacing) > 5e-4)
      throw Error(s.loc().str(), who + "soft.count does not fit size: size / (count - 1) gives spacings " +
                                     std::to_string(b.spacing) + " (x) and " + std::to_string(si) + " (" + "xyz"[i] +
                                     ") m; they must agree within 0.5 mm");
  }
  if (const ConfigNode* r = s.find("particle_radius")) {
    b.particle_radius = r->as_float();
    if (!(b.particle_radius > 0.001 && b.particle_radius < b.spacing / 2))
      throw Error(r->loc().str(), who + "soft.particle_radius must be in (0.001, spacing / 2 = " + std::to_string(b.spacing / 2) +
                                      ") m, got " + std::to_string(b.particle_radius));
  }
  if (const ConfigNode* k = s.find("stiffness")) {
    const std::vector<double> v = k->as_float_list();
    if (v.size() != 2 || !(v[0] > 0) || !(v[1] >= v[0]) || v[1] > 5000)
      throw Error(k->loc().str(), who + "soft.stiffness needs a range [lo, hi] N/m with 0 < lo <= hi <= 5000");
    b.stiffness = {v[0], v[1]};
  }
  if (const ConfigNode* d = s.find("damping")) {
    b.damping = d->as_float();
    if (!(b.damping >= 0 && b.damping < 100)) throw Error(d->loc().str(), who + "soft.damping must be in [0, 100) N s/m");
  }
  return b;
}

}  // namespace vtla::tasks
