#pragma once
// pick_place_soft (docs/sim.md, "pick_place_soft"): the UR5 + parallel gripper picks a soft object
// (a sponge, a folded towel) built as a MuJoCo 2.2 composite soft body and puts it on the plate;
// and its scripted expert. The object has no single rigid pose: every pose query reads the
// composite's particles (centroid, extent). No MuJoCo in this header.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "vtla/bench.hpp"

namespace vtla::bench {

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

class VTLA_API SoftPickPlaceEnv : public TaskEnv {
 public:
  SoftPickPlaceEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render);
  ~SoftPickPlaceEnv() override;
  SoftPickPlaceEnv(const SoftPickPlaceEnv&) = delete;
  SoftPickPlaceEnv& operator=(const SoftPickPlaceEnv&) = delete;

  void reset(const std::string& object, uint64_t seed, int cell) override;
  TaskObservation observe() override;
  void step(const Eigen::VectorXd& action) override;
  bool done() const override;
  bool success() const override;
  int steps() const override;
  int success_step() const override;
  const std::string& failure() const override;
  std::string prompt() const override;
  const std::string& object_name() const override;
  RobotState robot_state() const override;
  Eigen::Isometry3d tcp_pose() const override;
  double gripper_width() const override;  // sum of finger travels [m]
  std::vector<uint8_t> render(const std::string& camera) override;
  const TaskConfig& task() const override;
  const EndEffector& effector() const override;

  // Privileged state for the scripted expert and the tests.
  const ObjectSpec& object() const;
  const SoftBodySpec& soft() const;
  double object_mass() const;       // total (particles + centre), this episode's draw [kg]
  double object_friction() const;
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
  std::array<double, 2> plate_xy() const;
  double plate_top() const;
  std::array<double, 2> pad_normal_forces() const;  // total compression per pad [N]
  bool object_touches_pads() const;                 // any particle (or the centre) touches a pad
  bool object_on_plate() const;  // the placement part of success

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// The scripted expert for soft objects. With touch it closes slowly until both pads feel a target
// force (a soft object's force rises slowly as it compresses: the force, not a width, decides),
// checks after lifting that both pads press and the object rose with the gripper, and on a
// failed grasp re-opens and retries (at most max_retries) with a 1.6x firmer target. Without touch
// it closes to the width it sees (the object's extent) minus a fixed squeeze, and checks nothing.
class VTLA_API SoftScriptedExpert {
 public:
  SoftScriptedExpert(const SoftPickPlaceEnv& env, ExpertOptions options);
  ~SoftScriptedExpert();
  Eigen::VectorXd act(const SoftPickPlaceEnv& env);
  int retries() const;
  std::string phase() const;
  static constexpr double kBlindSqueeze = 0.006;  // m, the touch-off squeeze below the seen width

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtla::bench
