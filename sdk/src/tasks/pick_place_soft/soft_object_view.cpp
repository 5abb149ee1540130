// The pick-and-place expert's view of a soft body: its particles' centroid, extent and principal
// axis (tasks/pick_place/object_view.hpp), and the slow, force-decided grip a soft body needs.
#include <algorithm>
#include <cmath>

#include "tasks/pick_place/object_view.hpp"
#include "vtla/tasks/pick_place_soft.hpp"

namespace vtla::tasks::detail {

namespace {

const GripStyle kSoft = [] {
  GripStyle s;
  s.seed_mix = 0x50F7B0D1ull;
  s.speed = {0.17, 0.25};
  s.close_rate = {0.0008, 0.0015};
  s.offset_z = {-0.003, 0.003};
  s.contact = 0.2;
  s.slow_after_touch = true;
  s.miss_by_command = true;
  s.miss_margin = 0.03;
  s.lift_when_closed = true;
  return s;
}();

class SoftObjectView : public ObjectView {
 public:
  explicit SoftObjectView(const SoftPickPlaceEnv& env) : env_(env) {}
  Eigen::Vector3d position() const override { return env_.object_centroid(); }
  double bottom() const override { return env_.object_bottom(); }
  // The object's middle, the finger tips above the table.
  double grasp_height() const override { return std::max(env_.object_extent(Eigen::Vector3d::UnitZ()) / 2, 0.022); }
  // Across the particles' principal axis.
  double grasp_yaw() const override { return fold_half_turn(env_.object_long_axis_yaw() + M_PI / 2); }
  // The surface's extent across the grasp.
  double seen_width(double yaw) const override {
    return env_.object_extent(Eigen::Vector3d(std::cos(yaw), std::sin(yaw), 0.0));
  }
  const GripStyle& style() const override { return kSoft; }

 private:
  const SoftPickPlaceEnv& env_;
};

}  // namespace

std::unique_ptr<ObjectView> soft_object_view(const SoftPickPlaceEnv& env) { return std::make_unique<SoftObjectView>(env); }

}  // namespace vtla::tasks::detail
