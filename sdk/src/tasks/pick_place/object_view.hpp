#pragma once
// What the pick-and-place expert knows of the object it moves (internal to libvtla): where the
// object is and how to grasp it, from privileged state, and the grip style tuned for its kind of
// object. A rigid body is seen through its pose and size; a soft body through its particles.
#include <array>
#include <cstdint>
#include <memory>

#include <Eigen/Core>

namespace vtla::tasks {
class PickPlaceEnv;
class SoftPickPlaceEnv;
}  // namespace vtla::tasks

namespace vtla::tasks::detail {

// The tuned constants of one kind of object's grip (seeded ranges are [lo, hi]).
struct GripStyle {
  uint64_t seed_mix = 0;                 // xor-ed into the episode seed: the expert's own stream
  std::array<double, 2> speed{0, 0};     // m/s, the transport speed cap
  std::array<double, 2> close_rate{0, 0};  // m per step while closing
  std::array<double, 2> offset_z{0, 0};  // m, grasp height noise
  double contact = 0.3;                  // N: a pad feels the object
  // Touch: close at a third of the rate after the first touch (a soft body's force builds over
  // millimetres of squeeze and the fingers must not overshoot it).
  bool slow_after_touch = false;
  // The missed-grasp test: the commanded (not the measured) width fell `miss_margin` below the
  // seen width with no touch.
  bool miss_by_command = false;
  double miss_margin = 0.025;
  // Fully closed without reaching the force: lift what there is and let the lift check decide.
  bool lift_when_closed = false;
};

class ObjectView {
 public:
  virtual ~ObjectView() = default;
  virtual Eigen::Vector3d position() const = 0;  // the object's reference point (body origin / centroid)
  virtual double bottom() const = 0;             // its lowest point, z [m]
  virtual double grasp_height() const = 0;       // the pads' centre above the bottom [m]
  // The gripper yaw that closes across the narrow horizontal side, in (-pi/2, pi/2].
  virtual double grasp_yaw() const = 0;
  virtual double seen_width(double yaw) const = 0;  // what vision sees across a grasp at `yaw` [m]
  virtual const GripStyle& style() const = 0;
};

std::unique_ptr<ObjectView> rigid_object_view(const PickPlaceEnv& env);
std::unique_ptr<ObjectView> soft_object_view(const SoftPickPlaceEnv& env);

// Folds a gripper yaw into (-pi/2, pi/2] (the gripper is symmetric under a half turn).
double fold_half_turn(double phi);

}  // namespace vtla::tasks::detail
