// pick_place_gripper's environment: the scene (table, plate, one box or cylinder with seeded mass
// and friction, the UR5 + gripper with a wrist camera) and its success test; the rest is ArmTaskEnv.
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>

#include "tasks/common/arm_rig.hpp"
#include "tasks/common/geometry.hpp"
#include "vtla/tasks/pick_place.hpp"
#include "vtla/core/error.hpp"
#include "vtla/sim/sim.hpp"

namespace vtla::tasks {

PickPlaceEnv::PickPlaceEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> eef, bool render)
    : ArmTaskEnv(task, std::move(eef), render) {
  if (effector().action_space().dim != 10)
    throw Error(task.source, task.name + " needs a 10-D parallel-gripper action space; the effector has " +
                                 std::to_string(effector().action_space().dim));
  for (const ObjectSpec& o : task.objects)
    if (o.shape != "box" && o.shape != "cylinder")
      throw Error(o.node.loc().str(), "object '" + o.name + "': shape must be box or cylinder, got '" + o.shape + "'");
  // The home pose: tool down 30 cm above the table in front of the robot, elbow up.
  Eigen::Isometry3d home = Eigen::Isometry3d::Identity();
  home.linear() = detail::tool_down(0.0);
  home.translation() = Eigen::Vector3d(0.40, 0.0, 0.30);
  home_q_ = arm().solve_home(home);
}

PickPlaceEnv::~PickPlaceEnv() = default;

void PickPlaceEnv::reset(const std::string& name, uint64_t seed, int cell) {
  const EpisodeStart s = begin_episode(name, seed, cell);
  const ObjectSpec& o = object();
  sim::SceneBuilder b(task().name);
  arm().add_tabletop(b);
  arm().add_plate(b);
  detail::add_rigid_object(b, o, Eigen::Vector3d(s.xy[0], s.xy[1], o.size[2] / 2 + 1e-4), s.yaw, object_mass(),
                           object_friction());
  arm().load(arm().finish_scene(b, detail::kBaseShoulderExclude, detail::kGripperWristBody, detail::kGripperWristCamera));
  find_object_body("object");
  // Let the object settle on the table with the arm held at home, gripper open.
  arm().home(home_q_, arm().open_effector_q(home_q_), 2 * task().substeps);
}

bool PickPlaceEnv::succeeded() const {
  const double grasp_width = std::min(object().size[0], object().size[1]);
  return object_on_plate() && !object_touches_pads() && gripper_width() >= std::min(grasp_width + 0.01, 0.08);
}

std::vector<std::string> PickPlaceEnv::contact_pairs() const {
  const sim::Scene& sc = arm().scene();
  const mjModel* m = sc.model();
  const mjData* d = sc.data();
  std::vector<std::string> out;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    out.push_back(sc.body_name(m->geom_bodyid[c.geom1]) + "/" + sc.body_name(m->geom_bodyid[c.geom2]));
  }
  return out;
}

}  // namespace vtla::tasks
