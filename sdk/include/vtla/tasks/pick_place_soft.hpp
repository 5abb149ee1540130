#pragma once
// pick_place_soft (docs/tasks.md, "pick_place_soft"): the UR5 + parallel gripper picks a soft
// object (a sponge, a folded towel) built as a MuJoCo 2.2 composite soft body and puts it on the
// plate; its expert is PickPlaceExpert over the particles. The object has no single rigid pose:
// every pose query reads the composite's particles (centroid, extent). No MuJoCo in this header.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vtla/tasks/pick_place.hpp"

namespace vtla::tasks {

// An object's `soft:` block (shape soft_box): a MuJoCo <composite type="box"> whose shell of
// particles (spheres on radial slider joints around a free centre body, skinned for rendering)
// deforms under the fingers. The particle grid's spacing follows from the object's size and
// `count` (MuJoCo uses one spacing for all three axes, so size[i] / (count[i] - 1) must agree).
struct VTLA_API SoftBodySpec {
  std::array<int, 3> count{5, 4, 3};       // particles along x, y, z (each >= 2)
  double spacing = 0.02;                   // m, derived from size and count
  double particle_radius = 0.006;          // m, the spheres' radius (< spacing / 2)
  std::array<double, 2> stiffness{60, 120};  // N/m, each particle's radial spring, uniform per episode
  double damping = 0.3;                    // N s/m on each radial slider
  int particles() const;                   // shell particles the composite creates
  // Reads object `o`'s `soft:` block; Error at the block naming the bad key (soft.count, ...).
  static SoftBodySpec parse(const ObjectSpec& o);
};

class VTLA_API SoftPickPlaceEnv : public ArmTaskEnv {
 public:
  SoftPickPlaceEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render);
  ~SoftPickPlaceEnv() override;

  void reset(const std::string& object, uint64_t seed, int cell) override;

  // Privileged state for the scripted expert and the tests (object_mass() is the total of the
  // particles and the centre, this episode's draw [kg]).
  const SoftBodySpec& soft() const;
  double object_stiffness() const;  // this episode's radial spring per particle [N/m]
  int particle_count() const;       // particles in the compiled model
  Eigen::Vector3d object_centroid() const;  // mean of the particles' centres
  Eigen::Vector3d object_velocity() const;  // mean of the particles' velocities
  // The surface's extent along a direction: the particle bodies' span, i.e. the skin's, which is
  // what a camera sees (at rest: the configured size) [m].
  double object_extent(const Eigen::Vector3d& axis) const;
  // The same for the particles within `radius` of the line through `point` along `axis` (e.g.
  // between the pads: how far the fingers squeezed the surface there); 0 when none is that close.
  double object_extent_near(const Eigen::Vector3d& axis, const Eigen::Vector3d& point, double radius) const;
  double object_bottom() const;     // lowest particle surface point, z [m]
  // The direction of the object's long horizontal side from the particles' principal axis
  // (radians, folded into (-pi/2, pi/2]).
  double object_long_axis_yaw() const;
  // The particles' centroid within the plate's radius less 1 cm, their bottom on the plate's top,
  // their mean speed below 3 cm/s.
  bool object_on_plate() const override;

 protected:
  // On the plate, the pads off it and the gripper opened past the object.
  bool succeeded() const override;
  // Any particle or the centre body touches (object_touches_pads).
  bool is_object_geom(int geom) const override;

 private:
  void index_object();

  std::vector<SoftBodySpec> specs_;  // per task object, parsed once
  const SoftBodySpec* soft_ = nullptr;
  double stiffness_ = 0.0;
  Eigen::VectorXd home_q_;
  std::vector<int> particle_bodies_, particle_geoms_;  // the shell (not the centre)
  std::vector<char> object_geom_;                      // per model geom: part of the object
};

}  // namespace vtla::tasks
