#pragma once
// peg_insertion: the UR5 + parallel gripper, one peg per episode standing on the table at a
// seeded yaw, a fixed hole block whose hole fits the peg with a configured clearance; and its
// scripted expert with grasp retries and search-and-retry insertion (docs/tasks.md,
// "peg_insertion"). No MuJoCo in this header.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "vtla/tasks/arm_task_env.hpp"

namespace vtla::sim {
class Scene;
}

namespace vtla::tasks {

// One peg of the task file, checked: square (box, size = [side, side, length]), triangle
// (equilateral prism of three welded slabs, size = [side, side, length]) or round (cylinder, size = [diameter,
// diameter, length]), and its clearance (`clearance_mm`): the gap between a peg side and the
// hole wall facing it when the peg is centred (docs/tasks.md, "peg_insertion").
struct VTLA_API PegSpec {
  std::string shape;        // square | triangle | round
  double side = 0.0;        // side length (square, triangle) or diameter (round) [m]
  double length = 0.0;      // along the peg's axis [m]
  double clearance = 0.0;   // [m]
  // Distance from the peg's axis to its sides: the inradius (square: side/2, triangle:
  // side/(2 sqrt 3), round: the radius).
  double apothem() const;
  // The hole's sides: 4, 3, or `segments` (a polygon around the round peg).
  int hole_sides(int segments) const;
  // The angle the peg can turn and look the same (pi/2, 2 pi/3, 0 for round: any angle).
  double symmetry() const;
  // Across the pads of a grasp: the side (square), the diameter (round), or from a face to the
  // opposite edge (triangle: 3 x apothem less half the slab thickness the corners lose).
  double grasp_width() const;
  // How far the peg's axis sits from the pads' midpoint toward the face pad (triangle; 0 else).
  double grasp_offset() const;
  static constexpr double kSlab = 0.002;  // the triangle peg's slab thickness [m]
  // Parses and checks an object entry of a peg_insertion task (Error naming the file:line and key).
  static PegSpec from(const ObjectSpec& object);
};

class VTLA_API PegInsertionEnv : public ArmTaskEnv {
 public:
  PegInsertionEnv(const TaskConfig& task, std::shared_ptr<const EndEffector> effector, bool render);
  ~PegInsertionEnv() override;

  void reset(const std::string& object, uint64_t seed, int cell) override;
  std::string prompt() const override;  // "insert the <label> into the hole"

  // The occlusion rule: the TCP less than wrist_occlusion.height above the hole's top and within
  // wrist_occlusion.radius of the hole's axis (horizontally). observe() and render() blank the
  // wrist image (all zeros) while it holds.
  bool wrist_occluded() const;

  // Privileged state for the scripted expert (object_pose() is the peg's pose).
  const PegSpec& peg() const;
  std::array<double, 2> hole_xy() const;
  double hole_yaw() const;
  double hole_top() const;         // z of the walls' top [m]
  double insertion_depth() const;  // success depth below hole_top() [m]
  // How far the peg's bottom is below the hole's top (negative above it) while its axis is
  // inside the hole's footprint; -1 otherwise.
  double inserted_depth() const;
  // The pads' total forces in the pad frames (left, right): fx across, fy along the finger, fz
  // compression [N].
  std::array<tactile::Force3, 2> pad_totals() const;
  // Per pad (left, right): the compression-weighted mean position of the pad's contact points
  // along pad x (across the finger) [m], the centroid the taxels sample; NaN without contact.
  std::array<double, 2> pad_contact_centroid_x() const;
  // The compiled scene of the current episode (tests, diagnostics: the generated geometry).
  sim::Scene& scene();
  const sim::Scene& scene() const;

  struct Impl;

 protected:
  bool succeeded() const override;  // inserted to the success depth
  bool camera_blanked(const std::string& camera) const override;

 private:
  std::unique_ptr<Impl> impl_;
};

// A scripted peg-insertion expert on privileged state (peg pose before the grasp, the hole).
// With touch it closes to a pad force, checks the grasp after lifting (up to max_retries), reads
// the peg's position along the pads from the tactile contact centroid, and inserts with
// search-and-retry: a stall or a rise of the pads' shear above the hole lifts the peg and tries
// again at the next point of a small spiral (up to kInsertTries). Without touch it closes to the
// width vision gives, assumes the nominal grasp and pushes down once at its planned pose.
class VTLA_API PegExpert {
 public:
  static constexpr int kInsertTries = 10;
  PegExpert(const PegInsertionEnv& env, ExpertOptions options);
  ~PegExpert();
  Eigen::VectorXd act(const PegInsertionEnv& env);
  int retries() const;  // grasp retries + insertion retries
  int grasp_retries() const;
  int insert_retries() const;
  std::string phase() const;
  // The peg's axis in the tool frame (x along the pads, y across) as the expert believes it
  // after the grasp: from touch (tactile centroid), or nominal without touch.
  Eigen::Vector2d peg_in_hand() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace vtla::tasks
