#pragma once
// Scene::Impl, shared by the sim sources (not installed): the model and data MuJoCo compiled, and
// the warnings the process-wide handler recorded while this scene ran.
#include <mujoco/mujoco.h>

#include <mutex>
#include <string>
#include <vector>

#include "vtla/sim/sim.hpp"

namespace vtla::sim {

struct Scene::Impl {
  std::string source;
  mjModel* m = nullptr;
  mjData* d = nullptr;
  std::vector<std::string> handler_warnings;  // from mju_user_warning, since the last reset

  ~Impl() {
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

namespace detail {
// MuJoCo's XML parser keeps the model it parsed last in a process-wide slot (mj_saveLastXML writes
// it back), so every mj_loadXML and the save that follows a load hold this lock: scenes can then be
// loaded on several threads at once (worker pools), each save seeing its own load. Recursive, as
// urdf_as_mjcf holds it across the load it makes.
std::recursive_mutex& model_parse_mutex();
// A name from MuJoCo's name table ("" when unnamed).
std::string object_name(const mjModel* m, mjtObj type, int id);
// The id of a named object, or Error "<source>: unknown <what> 'name' (has: a, b, c)".
int id_of(const mjModel* m, mjtObj type, int count, const std::string& what, const std::string& name,
          const std::string& source);
// A project URDF as MJCF parts, through MuJoCo's own conversion (urdf_mjcf.cpp): the <asset>
// children and the <worldbody> children of the model mj_saveLastXML writes. Errors name the file.
struct MjcfParts {
  std::string assets;
  std::string worldbody;
};
MjcfParts urdf_as_mjcf(const std::string& urdf_path);
}  // namespace detail

}  // namespace vtla::sim
